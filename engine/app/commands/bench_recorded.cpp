// catchsim bench-recorded: a recorded campaign's speed against the same throws drawn.

#include "commands.hpp"

#include "../scenario_flags.hpp"

#include "catchsim/experiments/bench_recorded.hpp"
#include "catchsim/planners/planner.hpp"
#include "catchsim/planners/registry.hpp"

namespace catchsim::app {
namespace {

class BenchRecordedCommand final : public Command {
 public:
  explicit BenchRecordedCommand(const Context& context) : flags_(context) {}
  const char* name() const override { return "bench-recorded"; }
  const char* summary() const override {
    return "Trials per second of a campaign over recorded throws (read, cut and flown from a CSV recording of what "
           "the motion capture saw) against the synthetic campaign of the same throws, one worker each.";
  }
  void define(Options& o) override {
    o.option("--throws", throws_, "throws of the distribution").range(1, 100000).group("Throws");
    o.option("--planner", planner_, "planner spec").group("Planning");
    flags_.define(o, ScenarioFlags::kSimulation | ScenarioFlags::kDistribution);
    o.option("--dir", dir_, "where the two campaigns and the recording are written").group("Output");
    o.footer(planner_spec_help() + controller_spec_help());
  }
  int run(const Context& ctx, const Options& o) override {
    ScenarioFlags::Setup setup = flags_.resolve(o);
    const ThrowDistribution d = flags_.distribution(setup);
    print_bench_recorded(
        run_bench_recorded(setup.model, setup.description, d, setup.scenario, planner_, throws_, dir_), ctx.out);
    return 0;
  }

 private:
  int throws_ = 200;
  std::string planner_ = "ds";
  std::string dir_ = "bench-recorded";
  ScenarioFlags flags_;
};

}  // namespace

std::unique_ptr<Command> bench_recorded_command(const Context& context) {
  return std::make_unique<BenchRecordedCommand>(context);
}

}  // namespace catchsim::app
