// Every command, in the order `catchsim --help` lists them.

#include "commands.hpp"

namespace catchsim::app {

std::vector<std::unique_ptr<Command>> all_commands(const Context& context) {
  std::vector<std::unique_ptr<Command>> commands;
  for (auto make : {run_command, explain_command, campaign_command, sweep_command, summarize_command, merge_command, report_command,
                    throws_command, recording_command, bench_planners_command, bench_trial_command,
                    bench_recorded_command, bench_replay_command, bench_render_command, bench_camera_command, bench_peers_command,
                    bench_report_command,
                    replay_command, golden_command, thumbnail_command, plot_command, check_command,
                    mcap_dump_command, converge_command, bounce_command, reference_command})
    commands.push_back(make(context));
  return commands;
}

}  // namespace catchsim::app
