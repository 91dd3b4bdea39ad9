#pragma once
/// `catchsim sweep`: the same throws under each value (or grid of values) of configuration fields,
/// one campaign per point in DIR/points/NNN/, each resumable and shardable as any campaign, and a
/// table of success with its 95 % interval, failure modes and plan time per point and planner.

#include "catchsim/experiments/campaign.hpp"

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace catchsim {

/// One swept parameter: a field and its values, as given.
struct SweepParam {
  /// A field of the scenario's trial section ("mocap.latency", "cup.surface.restitution"),
  /// "planner" (the campaign's one planner), or "distribution.FIELD" (a field of the throw
  /// distribution file, e.g. "distribution.flight_mean").
  std::string name;
  std::vector<std::string> values;
  void fields(fields::Archive& a);
};

/// "NAME=V1,V2,..." (planner specs keep the commas inside their parentheses) or "NAME=LO:HI:N"
/// (N values from LO to HI, evenly); InputError naming --param and what is wrong.
SweepParam parse_sweep_param(const std::string& text);

/// Every point of the grid, one value per parameter, the last parameter varying fastest; at most
/// kMaxSweepPoints.
inline constexpr std::size_t kMaxSweepPoints = 10000;
std::vector<std::vector<std::string>> sweep_points(const std::vector<SweepParam>& params);

/// A camera by the name a `--param camera=NAME` value gives (a name under assets/cameras/ or a file).
using CameraNamed = std::function<CameraParams(const std::string&)>;

/// The base scenario and distribution with one point's values applied, the trial's through
/// TrialConfig::set_fields (a material through `pairs`); `camera=NAME` (through `camera_named`)
/// makes that camera the trial's only one and its sensing, before the other values (which may
/// then set its fields, cameras[0].rate_hz). InputError "--param NAME: ..." naming the field when
/// it is unknown or the value does not fit it.
void apply_sweep_point(const std::vector<SweepParam>& params, const std::vector<std::string>& values,
                       Scenario& scenario, ThrowDistribution& distribution, const PairTable* pairs = nullptr,
                       const CameraNamed& camera_named = {});

struct SweepConfig {
  Scenario scenario;  ///< the base every point starts from
  std::vector<SweepParam> params;
  int jobs = 0;
  std::string out_dir = "sweep";
  bool resume = false;
  ProgressStyle progress_style = ProgressStyle::Lines;
  ProgressCallback on_progress;  ///< every point's campaign's, with the point set; empty: none
  std::ostream* notes = nullptr;  ///< as CampaignConfig::notes
  std::function<std::unique_ptr<CameraRenderer>(const TrialConfig&)> cameras;  ///< as CampaignConfig::cameras
  CameraNamed camera_named;  ///< resolves --param camera=NAME; empty: that parameter is refused
};

struct SweepRow {
  std::vector<std::string> values;  ///< one per parameter
  PlannerSummary summary;
};

struct SweepSummary {
  std::vector<std::string> params;
  std::vector<SweepRow> rows;  ///< point by point, planners in the campaign's order
  /// What every point shares, from the first point's manifest: its throws, their distribution
  /// and seed, and the profile the settings started from (empty: none).
  int throws = 0;
  std::string distribution, profile;
  std::uint64_t seed = 0;
};

/// Runs (or resumes) every point: DIR/sweep.json records the parameters (a --resume must give the
/// same ones), and each point is a campaign in DIR/points/NNN/. Writes DIR/sweep.txt, sweep.csv and
/// sweep_summary.json.
SweepSummary run_sweep(const RobotModel& model, const RobotDescription& description,
                       const ThrowDistribution& distribution, const SweepConfig& config, std::ostream* progress);

/// Joins the shards of one sweep point by point into out_dir (each as merge_campaigns checks
/// campaign shards), after checking that they swept the same parameters.
SweepSummary merge_sweeps(const std::vector<std::string>& shard_dirs, const std::string& out_dir);

/// DIR's summary, from its sweep.json and each point's results.
SweepSummary summarize_sweep(const std::string& dir);
void print_sweep_summary(const SweepSummary& s, std::ostream& out);
void write_sweep_summary(const SweepSummary& s, const std::string& dir);

}  // namespace catchsim
