#pragma once
// Every catchsim subcommand, one file each; the context gives their defaults (the assets).

#include "../cli.hpp"
#include "../recording_flags.hpp"
#include "../scenario_flags.hpp"

#include "catchsim/experiments/campaign.hpp"
#include "catchsim/throws/throw.hpp"
#include "catchsim/sim/trial.hpp"

#include <memory>
#include <optional>
#include <string>

namespace catchsim::app {

/// Every command below, in the order `catchsim --help` lists them.
std::vector<std::unique_ptr<Command>> all_commands(const Context& context);

std::unique_ptr<Command> run_command(const Context& context);
std::unique_ptr<Command> campaign_command(const Context& context);
std::unique_ptr<Command> sweep_command(const Context& context);
std::unique_ptr<Command> summarize_command(const Context& context);
std::unique_ptr<Command> merge_command(const Context& context);
std::unique_ptr<Command> report_command(const Context& context);
std::unique_ptr<Command> throws_command(const Context& context);
std::unique_ptr<Command> recording_command(const Context& context);
std::unique_ptr<Command> bench_planners_command(const Context& context);
std::unique_ptr<Command> bench_trial_command(const Context& context);
std::unique_ptr<Command> bench_recorded_command(const Context& context);
std::unique_ptr<Command> bench_replay_command(const Context& context);
std::unique_ptr<Command> bench_render_command(const Context& context);
std::unique_ptr<Command> bench_camera_command(const Context& context);
std::unique_ptr<Command> bench_peers_command(const Context& context);
std::unique_ptr<Command> bench_report_command(const Context& context);
std::unique_ptr<Command> replay_command(const Context& context);
std::unique_ptr<Command> golden_command(const Context& context);
std::unique_ptr<Command> thumbnail_command(const Context& context);
std::unique_ptr<Command> plot_command(const Context& context);
std::unique_ptr<Command> check_command(const Context& context);
std::unique_ptr<Command> explain_command(const Context& context);
std::unique_ptr<Command> mcap_dump_command(const Context& context);
std::unique_ptr<Command> converge_command(const Context& context);
std::unique_ptr<Command> bounce_command(const Context& context);
std::unique_ptr<Command> reference_command(const Context& context);

/// What `run` flies, from its flags: the robot, the trial's configuration and its throw or recorded
/// flight. The Python package's trials take the same options through it, so that a trial there is
/// the CLI's trial.
class RunFlags {
 public:
  explicit RunFlags(const Context& context);
  /// --planner, --oracle, --throw, --index, --recorded, --throw-id, the scenario's and the recording's flags.
  void define(Options& o);
  struct Resolved {
    ScenarioFlags::Setup setup;
    TrialConfig trial;
    Throw ball_throw;  ///< a recorded flight's state at its first sample
    std::optional<RecordedFlight> flight;
  };
  /// InputError naming the flag for a bad or contradictory request.
  Resolved resolve(const Options& o) const;
  /// --config as if given (ScenarioFlags::set_config).
  void set_config(const std::string& path) { scenario_.set_config(path); }

 private:
  RecordedFlight recorded_throw(const Options& o) const;

  ScenarioFlags scenario_;
  RecordingFlags recording_;
  std::vector<std::string> planner_;
  bool oracle_ = false;
  std::string throw_text_, recorded_, throw_id_;
  std::uint64_t index_ = 0;
};

/// A campaign's listed throws (campaign, converge): none when its throws are drawn; else the file's
/// rows, the campaign as many throws as they are unless its count was given (`counted`), which may
/// not be more. InputError for --recorded with them.
std::vector<ResolvedThrow> campaign_listed_throws(const ScenarioFlags& flags, ScenarioFlags::Setup& setup, bool counted,
                                                  bool recorded);
/// --jobs as given, with a note on stderr when it asks for more threads than the machine has (the
/// campaign runs on at most that many, and never more than it has trials).
int checked_jobs(const Context& ctx, int jobs);
/// --progress (bar, lines, none or auto), and the stream and style it stands for.
void define_progress(Options& o, std::string& progress);
std::ostream* progress_stream(const Context& ctx, const std::string& progress, ProgressStyle& style);

/// A trial's result as `run` prints it: a few lines, or one JSON object (naming the recorded
/// throw, when it flew one).
void print_trial(std::ostream& out, const TrialResult& r, const Throw& t, const TrialConfig& c, bool as_json,
                 const RecordedFlight* recorded = nullptr);

}  // namespace catchsim::app
