// catchsim bench-camera: a camera frame's cost and the ball detector's accuracy.

#include "commands.hpp"

#include "../scenario_flags.hpp"

#include "catchsim/viz/bench_camera.hpp"

namespace catchsim::app {
namespace {

class BenchCameraCommand final : public Command {
 public:
  explicit BenchCameraCommand(const Context& context) : flags_(context) {}
  const char* name() const override { return "bench-camera"; }
  const char* summary() const override {
    return "What one camera frame costs (render and read-back, noise, ball detection) at 424x240 and 848x480 on "
           "this machine's EGL renderer, and the detector's accuracy against the ball's true position by distance.";
  }
  void define(Options& o) override {
    o.option("--frames", frames_, "moments of the throw's flight rendered at each size").range(2, 100000).group("Benchmark");
    flags_.define(o, ScenarioFlags::kSimulation | ScenarioFlags::kDistribution);
  }
  int run(const Context& ctx, const Options& o) override {
    ScenarioFlags::Setup setup = flags_.resolve(o);
    const ThrowDistribution d = flags_.distribution(setup);
    // The camera measured is the scenario's first (--camera), d435_848x480 without one; the throw
    // it watches flies under the motion capture, so that every frame sees the same flight.
    TrialConfig& trial = setup.scenario.trial;
    const CameraParams camera =
        trial.cameras.empty() ? load_camera(ctx.assets + "/cameras/d435_848x480.json") : trial.cameras.front();
    trial.sensing = "mocap";
    trial.cameras.clear();
    print_bench_camera(run_bench_camera(setup.model, setup.description, d, trial, camera, frames_), ctx.out);
    return 0;
  }

 private:
  int frames_ = 60;
  ScenarioFlags flags_;
};

}  // namespace

std::unique_ptr<Command> bench_camera_command(const Context& context) {
  return std::make_unique<BenchCameraCommand>(context);
}

}  // namespace catchsim::app
