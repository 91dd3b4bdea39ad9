// catchsim bench-trial: what a closed-loop trial costs against its physics alone.

#include "commands.hpp"

#include "../scenario_flags.hpp"

#include "catchsim/planners/planner.hpp"
#include "catchsim/planners/registry.hpp"
#include "catchsim/sim/bench_trial.hpp"

namespace catchsim::app {
namespace {

class BenchTrialCommand final : public Command {
 public:
  explicit BenchTrialCommand(const Context& context) : flags_(context) {}
  const char* name() const override { return "bench-trial"; }
  const char* summary() const override {
    return "Cost of a closed-loop trial against its bare physics steps, with the breakdown (physics, estimation, "
           "planning, control) and the real-time factor, over nominal throws; and, throw by throw in turn, the same "
           "with the contact catchsim had before the pair table.";
  }
  void define(Options& o) override {
    o.option("--throws", throws_, "nominal throws to run (trial indices 0..N-1)").range(1, 1000000).group("Throws");
    o.option("--planner", planner_, "planner spec").group("Planning");
    flags_.define(o, ScenarioFlags::kSimulation);
    o.flag("--no-before", no_before_, "measure the configuration alone, not also with the contact before the pair table")
        .group("Output");
    o.option("--json", json_, "also write the figures as JSON to this file").group("Output");
    o.footer(planner_spec_help() + controller_spec_help());
  }
  int run(const Context& ctx, const Options& o) override {
    const ScenarioFlags::Setup setup = flags_.resolve(o);
    TrialConfig c = setup.scenario.trial;
    c.planner = planner_;
    std::vector<TrialConfig> configs = {c};
    if (!no_before_) configs.push_back(contact_before_pairs(c));
    const std::vector<TrialBenchReport> reports = run_bench_trials(setup.model, setup.description, configs, throws_);
    const TrialBenchReport* before = reports.size() > 1 ? &reports[1] : nullptr;
    print_bench_trial(reports[0], before, c, ctx.out);
    if (!json_.empty()) write_bench_trial_json(reports[0], before, c, json_);
    return 0;
  }

 private:
  int throws_ = 50;
  std::string planner_ = "ds";
  std::string json_;
  bool no_before_ = false;
  ScenarioFlags flags_;
};

}  // namespace

std::unique_ptr<Command> bench_trial_command(const Context& context) { return std::make_unique<BenchTrialCommand>(context); }

}  // namespace catchsim::app
