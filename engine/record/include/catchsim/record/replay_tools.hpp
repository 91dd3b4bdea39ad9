#pragma once
/// Re-simulating, verifying, summarising and comparing replay files (`catchsim replay`), and the
/// golden replay set (`catchsim golden`).

#include <iosfwd>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "catchsim/record/recorder.hpp"
#include "catchsim/replays/replay.hpp"

namespace catchsim {

/// What a replay re-simulates from: its own robot files and configuration, and the throw.
struct ReplayInputs {
  RobotModel model;
  RobotDescription description;
  TrialConfig config;
  Throw ball_throw;
  std::optional<RecordedFlight> recorded;  ///< a trial from a recording flies this instead
};
/// Meshes referenced by the recorded URDF resolve in mesh_dir (the assets' robot directory). When
/// `loaded` was parsed from the very URDF text recorded, it is used instead of parsing again.
ReplayInputs replay_inputs(const replay::Replay& r, const std::string& mesh_dir,
                           const RobotDescription* loaded = nullptr);

struct Divergence {
  double t = 0.0;
  std::string channel, field;
  std::string recorded, now;
};

struct VerifyReport {
  bool bitwise = false;  ///< fingerprints match, so the comparison is bit for bit
  double tolerance = 0.0;
  std::size_t samples_compared = 0;
  std::optional<Outcome> recorded_outcome;  ///< none when the recording, cut short, holds none
  Outcome outcome = Outcome::Missed;
  std::optional<Divergence> divergence;  ///< the first one, if any
  double seconds = 0.0;                  ///< wall-clock time of the re-simulation
  bool ok() const { return !divergence.has_value(); }
};

/// Tolerance on every state field when the build fingerprint differs (m, m/s, rad, rad/s).
inline constexpr double kCrossBuildTolerance = 1e-6;

/// Re-simulates and compares with the recording: the outcome exactly; the state stream bit for bit
/// when the fingerprint matches, else within kCrossBuildTolerance. A salvaged (cut-short) file is
/// compared over the samples it holds. A trial that saw by camera draws its frames through
/// `cameras` (a renderer for its description and configuration; the layer above has one).
using CameraRenderers = std::function<std::unique_ptr<CameraRenderer>(const RobotDescription&, const TrialConfig&)>;
VerifyReport verify_replay(const replay::Replay& r, const std::string& mesh_dir,
                           const RobotDescription* loaded = nullptr, const CameraRenderers& cameras = {});
void print_verify_report(const replay::Replay& r, const VerifyReport& report, std::ostream& out);

/// `replay --info`: throw, configuration, plans, outcome and timing, without simulating.
void print_replay_info(const replay::Replay& r, std::ostream& out);

/// `replay --diff A B`: the configuration fields, outcome and first state divergence that differ.
/// Returns true when the two are the same trial with the same result.
bool diff_replays(const replay::Replay& a, const replay::Replay& b, std::ostream& out);

/// One golden case of replays/golden/cases.json: a name, why it is kept, the trial configuration
/// (the defaults with the case's "config" patch applied), and its throw: given, drawn from a
/// distribution with the configuration's seed and index, a recorded throw (a recording under the
/// assets and its throw_id), or else the nominal throw.
/// The configuration a golden case's `config` patches: its ball and cup by name (empty: the
/// case was recorded before balls and cups were described, and keeps that physics).
using GoldenDefaults = std::function<TrialConfig(const std::string& ball, const std::string& cup)>;

struct GoldenCase {
  std::string name, why;
  std::string ball, cup;  ///< names under assets/balls/ and assets/cups/; empty for the older cases
  TrialConfig config;
  bool has_throw = false;
  Throw ball_throw;
  std::string distribution;
  std::string recorded;  ///< relative to the assets directory
  std::int64_t throw_id = 0;
  std::optional<RecordedFlight> flight;  ///< resolved from `recorded`
  const GoldenDefaults* defaults = nullptr;  ///< while reading: the configuration `config` patches
  void fields(fields::Archive& a);
};
/// Reads the cases, each over its defaults, and resolves their throws.
std::vector<GoldenCase> load_golden_cases(const std::string& path, const GoldenDefaults& defaults, const RobotModel& model,
                                          const std::string& assets_dir);
/// The golden cases' defaults: the shipped ball and cup of those names with their pairs; for the
/// cases recorded before balls and cups were described, assets/ball.json, the URDF's cup (the
/// former links.json cup's inside) and the product rule, with no finer step near the floor, no
/// warm start and the velocity loop's lag on the command.
GoldenDefaults golden_defaults(const std::string& assets_dir);
/// Records every case into dir/NAME.mcap and prints one line each: with `description`, or a case
/// from before balls and cups were described with the URDF of its own recording there (its cup).
void update_golden(const std::vector<GoldenCase>& cases, const RobotModel& model, const RobotDescription& description,
                   const std::string& dir, const std::string& mesh_dir, std::ostream& out);

}  // namespace catchsim
