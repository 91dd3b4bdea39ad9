#pragma once
// The option groups every command that builds a scenario shares, so that each knob has one flag
// meaning one thing everywhere: the robot's files, the ball, motion capture, the estimator, the
// physics, the planning latency and the cup, the throws, and --config. A scenario is resolved as
// the defaults, then the --config file, then the flags given.

#include "cli.hpp"

#include "catchsim/experiments/store.hpp"
#include "catchsim/throws/throws.hpp"
#include "catchsim/sim/robot_description.hpp"

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace catchsim::app {

/// Each named number flag with the trial field it sets ("--noise", "mocap.noise_sigma"), in --help's order.
std::vector<std::pair<std::string, std::string>> scenario_flag_fields();

/// Exactly n comma-separated finite numbers given to `flag`, `layout` naming them ("x,y,z").
std::vector<double> parse_numbers(const std::string& flag, const std::string& text, int n, const std::string& layout);

class ScenarioFlags {
 public:
  enum Groups : unsigned {
    kRobot = 1,         ///< --robot
    kSimulation = 2,    ///< --profile, --config, --urdf, --links, the ball, mocap, estimator, actuation, physics, latency, cup
    kDistribution = 4,  ///< --distribution, --seed
    kThrowsFile = 8,    ///< --throws-file; a command without it refuses a scenario that lists its throws
  };
  /// The defaults: the assets' files, and `distribution` for the throws.
  explicit ScenarioFlags(const Context& context, const std::string& distribution = "fig5");
  ScenarioFlags(const ScenarioFlags&) = delete;
  ScenarioFlags& operator=(const ScenarioFlags&) = delete;

  void define(Options& options, unsigned groups);

  /// The scenario with its robot loaded (the description only for kSimulation).
  struct Setup {
    Scenario scenario;
    RobotModel model;
    RobotDescription description;
  };
  Setup resolve(const Options& options) const;
  /// The scenario's throw distribution (recording its file in scenario.inputs.distribution).
  ThrowDistribution distribution(Setup& setup) const;
  /// The input files' hashes; when the --config file recorded hashes, each file must still match.
  void hash_inputs(Setup& setup) const;
  /// The scenario's listed throws (--throws-file, or a configuration's throws_file), aimed at the
  /// start catch point where the file gives no aim; none when the throws are drawn.
  std::vector<ResolvedThrow> listed_throws(Setup& setup) const;
  /// The scenario with no flag and no configuration given (the assets' ball, cup and pairs):
  /// what summaries name changed settings against.
  Scenario builtin() const;
  /// --config as if given: a scenario file, or a campaign directory (its manifest).
  void set_config(const std::string& path) { config_ = path; }

 private:
  Scenario defaults() const;
  void read_config(Scenario& s) const;
  /// --config holds the scenario's JSON itself rather than a file's path.
  bool inline_config() const;
  /// --config's file: a campaign directory stands for its manifest.json.
  std::string config_file() const;
  void apply_paths(const Options& options, Scenario& s) const;
  /// Loads the configuration's plug-ins and --plugin's, recording each with its hash in s.plugins
  /// (a recorded hash must still hold).
  void load_plugins(Scenario& s) const;
  /// A value the command line gave, with the flag that gave it.
  struct Given {
    std::string flag;
    TrialConfig::FieldValue value;
  };
  /// The trial fields the flags given set, in the order applied.
  std::vector<Given> given_values(const Options& options) const;

  const Context& context_;
  unsigned groups_ = 0;
  std::string config_, profile_;
  std::string robot_, urdf_, links_, ball_, cup_, pairs_, distribution_, throws_file_;
  std::uint64_t seed_ = 1;
  std::map<std::string, double> numbers_;  ///< by flag; nodes stay put, so the options can bind to them
  std::string bias_, spin_, estimator_ = "parabola";
  std::vector<std::string> sets_;  ///< --set PATH=VALUE
  std::vector<std::string> cameras_;  ///< --camera NAME|FILE
  std::vector<std::string> plugins_;
  std::string controller_ = "pd";
  bool drag_ = false, recorded_errors_ = false;
};

}  // namespace catchsim::app
