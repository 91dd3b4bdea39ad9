// catchsim bench-planners: the paper's Table I.

#include "commands.hpp"

#include "../scenario_flags.hpp"

#include "catchsim/throws/bench_planners.hpp"
#include "catchsim/planners/planner.hpp"

namespace catchsim::app {
namespace {

class BenchPlannersCommand final : public Command {
 public:
  explicit BenchPlannersCommand(const Context& context) : flags_(context, "table1") {}
  const char* name() const override { return "bench-planners"; }
  const char* summary() const override {
    return "The paper's Table I: every planner on the same throws from the robot's start state, one thread; "
           "success, computation time and cost beside the paper's numbers.";
  }
  void define(Options& o) override {
    o.option("--throws", config_.throws, "generated throws").range(1, 100000000).group("Throws");
    flags_.define(o, ScenarioFlags::kRobot | ScenarioFlags::kDistribution);
    o.option("--throws-file", config_.throws_file, "throws from this CSV instead (as `catchsim throws --out` writes: "
                                                   "px,py,pz,vx,vy,vz in the world at t = 0)")
        .excludes("--distribution")
        .excludes("--throws")
        .excludes("--seed")
        .group("Throws");
    o.option("--planner", planners_, "planner spec, repeat for several (see below)")
        .shown_default("DS at the paper's three grids, and SQP")
        .group("Planning");
    o.option("--threshold-ms", config_.threshold_ms, "computation threshold: a slower plan is a failure").group("Planning");
    o.option("--json", json_, "also write the table as JSON to this file").group("Output");
    o.footer(planner_spec_help());
  }
  int run(const Context& ctx, const Options& o) override {
    ScenarioFlags::Setup setup = flags_.resolve(o);
    if (!planners_.empty()) config_.planners = planners_;
    config_.seed = setup.scenario.campaign.seed;
    if (config_.throws_file.empty()) config_.distribution = flags_.distribution(setup);
    const BenchReport report = run_bench_planners(setup.model, config_, &ctx.err);
    print_bench_table(report, ctx.out);
    if (!json_.empty()) write_bench_json(report, json_);
    return 0;
  }

 private:
  BenchConfig config_;
  std::vector<std::string> planners_;
  std::string json_;
  ScenarioFlags flags_;
};

}  // namespace

std::unique_ptr<Command> bench_planners_command(const Context& context) {
  return std::make_unique<BenchPlannersCommand>(context);
}

}  // namespace catchsim::app
