// catchsim bench-replay: what recording costs, how big replays are, how fast they verify.

#include "commands.hpp"

#include "../scenario_flags.hpp"

#include "catchsim/record/bench_replay.hpp"

namespace catchsim::app {
namespace {

class BenchReplayCommand final : public Command {
 public:
  explicit BenchReplayCommand(const Context& context) : flags_(context) {}
  const char* name() const override { return "bench-replay"; }
  const char* summary() const override {
    return "What recording adds to a trial, replay file sizes, and verification speed, over throws of a "
           "distribution (fig5) with DS.";
  }
  void define(Options& o) override {
    o.option("--throws", throws_, "throws (trial indices 0..N-1)").range(1, 1000000).group("Throws");
    flags_.define(o, ScenarioFlags::kSimulation | ScenarioFlags::kDistribution);
    o.option("--dir", dir_, "scratch directory for the replay files").group("Output");
  }
  int run(const Context& ctx, const Options& o) override {
    ScenarioFlags::Setup setup = flags_.resolve(o);
    const ThrowDistribution d = flags_.distribution(setup);
    print_bench_replay(run_bench_replay(setup.model, setup.description, d, setup.scenario.trial, throws_, dir_,
                                        ctx.assets + "/robot"),
                       ctx.out);
    return 0;
  }

 private:
  int throws_ = 50;
  std::string dir_ = "bench-replay";
  ScenarioFlags flags_;
};

}  // namespace

std::unique_ptr<Command> bench_replay_command(const Context& context) {
  return std::make_unique<BenchReplayCommand>(context);
}

}  // namespace catchsim::app
