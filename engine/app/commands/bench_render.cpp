// catchsim bench-render: EGL start-up, a thumbnail's cost, and what thumbnails add to a trial.

#include "commands.hpp"

#include "../scenario_flags.hpp"

#include "catchsim/viz/bench_render.hpp"

namespace catchsim::app {
namespace {

class BenchRenderCommand final : public Command {
 public:
  explicit BenchRenderCommand(const Context& context) : flags_(context) {}
  const char* name() const override { return "bench-render"; }
  const char* summary() const override {
    return "EGL start-up, the cost of a 320x240 thumbnail, and what a thumbnail adds to a trial.";
  }
  void define(Options& o) override {
    o.option("--renders", renders_, "thumbnails to time").range(1, 1000000).group("Benchmark");
    o.option("--throws", throws_, "throws, each run alone and with a thumbnail").range(1, 1000000).group("Throws");
    flags_.define(o, ScenarioFlags::kSimulation | ScenarioFlags::kDistribution);
    o.option("--dir", dir_, "scratch directory").group("Output");
  }
  int run(const Context& ctx, const Options& o) override {
    ScenarioFlags::Setup setup = flags_.resolve(o);
    const ThrowDistribution d = flags_.distribution(setup);
    print_bench_render(
        run_bench_render(setup.model, setup.description, d, setup.scenario.trial, renders_, throws_, dir_), ctx.out);
    return 0;
  }

 private:
  int renders_ = 50, throws_ = 30;
  std::string dir_ = "bench-render";
  ScenarioFlags flags_;
};

}  // namespace

std::unique_ptr<Command> bench_render_command(const Context& context) {
  return std::make_unique<BenchRenderCommand>(context);
}

}  // namespace catchsim::app
