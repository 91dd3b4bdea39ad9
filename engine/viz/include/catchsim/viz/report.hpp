#pragma once
/// Plots of one trial (the paper's Fig. 6 and 7) and the self-contained HTML report of a campaign
/// (`catchsim report DIR`): summary table, the throws from above and from the side with the robot's
/// reach (Fig. 5), success rate against throw speed and arrival point with 95 % intervals, compute
/// time per planner, and the failures' thumbnails. Every figure is drawn once (figure.hpp) and
/// written as PNG, SVG, PDF and CSV; the page embeds the SVGs.

#include <iosfwd>
#include <string>

#include "catchsim/viz/figure.hpp"
#include "catchsim/replays/replay.hpp"

namespace catchsim {

struct SweepSummary;

/// Desired (dashed) against actual (solid) positions over the trial from the replay's exact states:
/// the six arm joints in degrees and the base's x and y in metres, one panel each, and the tracking
/// error (actual - desired) of the arm and of the base below them; the catch time (or the closest
/// approach) from the recorded outcome marked in every panel. Its data: every state's values.
Figure joint_tracking_figure(const replay::Replay& r);

struct ReportSummary {
  std::string path;
  int images = 0;              ///< pictures on the page: inline SVG figures and <img> thumbnails
  int figures = 0;             ///< of which figures, each also written as PNG, PDF and CSV
  int failure_thumbnails = 0;  ///< of which thumbnails
  std::string figures_dir;     ///< where the figures' files are
  std::string note;            ///< why something is missing (the robot's reach), if it is
};

/// Writes the report of campaign DIR (from DIR/manifest.json, DIR/results.jsonl, the robot file the
/// manifest names, and the thumbnails in DIR/thumbnails/) to out_path, or DIR/report.html when that
/// is empty; it reads, and draws no thumbnail (the report command draws the missing ones first).
/// `thumbnails_note` is said above the failures (how many were drawn, or why none could be). The
/// figures are inline SVG, so the page is one self-contained file; their PNG, SVG, PDF and CSV
/// files go to DIR/figures/ (beside an --out page: NAME-figures/).
ReportSummary write_campaign_report(const std::string& dir, const std::string& out_path,
                                    const std::string& thumbnails_note = "");

/// Success (%) against a sweep's first parameter with 95 % interval bars, one line per planner and
/// combination of the others; grouped bars per point when the first parameter is not a number.
Figure sweep_figure(const SweepSummary& s);

/// The report of sweep DIR (its table and figure, inline SVG) to out_path, or DIR/report.html.
ReportSummary write_sweep_report(const std::string& dir, const std::string& out_path);

}  // namespace catchsim
