#pragma once
/// Plots of one trial (the paper's Fig. 6 and 7) and the self-contained HTML report of a campaign
/// (`catchsim report DIR`): summary table, the throws in 3D (Fig. 5), success rate against throw
/// speed and arrival point, compute time per planner, and the failures' thumbnails.

#include <iosfwd>
#include <string>

#include "catchsim/viz/image.hpp"
#include "catchsim/replays/replay.hpp"

namespace catchsim {

struct SweepSummary;

/// Desired (dashed) against actual (solid) joint positions over the trial: the six arm joints in
/// degrees and the base's x and y in metres, one panel each.
Image joint_tracking_plot(const replay::Replay& r, int panel_width = 320, int panel_height = 220);

struct ReportSummary {
  std::string path;
  int images = 0;             ///< <img> elements written
  int failure_thumbnails = 0;
  bool rendered_3d = false;   ///< the Fig. 5 picture (needs EGL)
  std::string note;           ///< why something is missing, if it is
};

/// Writes the report of campaign DIR (from DIR/manifest.json, DIR/results.jsonl, the robot files the
/// manifest names, and DIR/thumbnails/ when the campaign drew them) to out_path, or DIR/report.html
/// when that is empty. Every image is embedded, so the page is one self-contained file.
ReportSummary write_campaign_report(const std::string& dir, const std::string& out_path);

/// Success (%) against a sweep's first parameter, one line per planner and combination of the
/// others, its 95 % interval dashed; a bar per point when the first parameter is not a number.
Image sweep_figure(const SweepSummary& s);

/// The report of sweep DIR (its table and figure) to out_path, or DIR/report.html.
ReportSummary write_sweep_report(const std::string& dir, const std::string& out_path);

/// Standard base64 (RFC 4648), for data: URIs.
std::string base64(const std::string& bytes);

}  // namespace catchsim
