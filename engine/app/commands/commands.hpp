#pragma once
// Every catchsim subcommand, one file each; the context gives their defaults (the assets).

#include "../cli.hpp"

#include "catchsim/experiments/campaign.hpp"
#include "catchsim/experiments/throw.hpp"
#include "catchsim/sim/trial.hpp"

#include <memory>
#include <string>

namespace catchsim::app {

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
std::unique_ptr<Command> bench_report_command(const Context& context);
std::unique_ptr<Command> replay_command(const Context& context);
std::unique_ptr<Command> golden_command(const Context& context);
std::unique_ptr<Command> thumbnail_command(const Context& context);
std::unique_ptr<Command> plot_command(const Context& context);
std::unique_ptr<Command> check_command(const Context& context);
std::unique_ptr<Command> mcap_dump_command(const Context& context);
std::unique_ptr<Command> converge_command(const Context& context);

/// --progress (bar, lines, none or auto), and the stream and style it stands for.
void define_progress(Options& o, std::string& progress);
std::ostream* progress_stream(const Context& ctx, const std::string& progress, ProgressStyle& style);

/// A trial's result as `run` prints it: a few lines, or one JSON object (naming the recorded
/// throw, when it flew one).
void print_trial(std::ostream& out, const TrialResult& r, const Throw& t, const TrialConfig& c, bool as_json,
                 const RecordedFlight* recorded = nullptr);

}  // namespace catchsim::app
