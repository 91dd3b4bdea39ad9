// catchsim bench-peers: one catch as a scene for other simulators, and catchsim's cost on it.

#include "commands.hpp"

#include "../scenario_flags.hpp"

#include "catchsim/sim/peer_scene.hpp"

#include <algorithm>
#include <cstdio>

namespace catchsim::app {
namespace {

class BenchPeersCommand final : public Command {
 public:
  explicit BenchPeersCommand(const Context& context) : flags_(context) {}
  const char* name() const override { return "bench-peers"; }
  const char* summary() const override {
    return "The nominal throw's DS trial as a scene other simulators run (the robot and its cup as URDF, the ball, "
           "the joint velocity commands, one per physics step; bench/peers/ runs MuJoCo and PyBullet on it), and "
           "catchsim's cost per step and trajectories on it.";
  }
  void define(Options& o) override {
    o.option("--scene", scene_, "directory to write the scene to (robot.urdf, meshes/, scene.json)").group("Output");
    o.option("--out", out_, "also write catchsim's figures and trajectories as a peer result (JSON)").group("Output");
    o.option("--repeat", repeat_, "times the commands are played, each in a fresh world").range(1, 10000).group("Benchmark");
    o.option("--planner", planner_, "planner spec of the trial whose commands are recorded").group("Planning");
    flags_.define(o, ScenarioFlags::kSimulation);
  }
  int run(const Context& ctx, const Options& o) override {
    const ScenarioFlags::Setup setup = flags_.resolve(o);
    TrialConfig c = setup.scenario.trial;
    c.planner = planner_;
    const PeerScene scene = record_peer_scene(setup.model, setup.description, c, nominal_throw(setup.model));
    std::vector<double> us;
    PeerRun first;
    for (int k = 0; k < repeat_; ++k) {
      PeerRun r = run_peer_scene(scene, setup.model);
      us.push_back(1e6 * r.seconds / static_cast<double>(scene.commands.size()));
      if (k == 0) first = std::move(r);
    }
    std::vector<double> sorted = us;
    std::sort(sorted.begin(), sorted.end());
    const double median = sorted[sorted.size() / 2], best = sorted.front();
    char line[200];
    std::snprintf(line, sizeof line, "bench-peers: %zu steps of %.4g s, %d runs: %.2f us a step (median), %.2f best; %.1fx real time\n",
                  scene.commands.size(), scene.world.dt, repeat_, median, best, 1e6 * scene.world.dt / median);
    ctx.out << line;
    if (!scene_.empty()) {
      write_peer_scene(scene, first, median, scene_);
      ctx.out << "bench-peers: scene written to " << scene_ << "/scene.json\n";
    }
    if (!out_.empty()) write_peer_result(scene, first, median, best, out_);
    return 0;
  }

 private:
  std::string scene_, out_, planner_ = "ds";
  int repeat_ = 20;
  ScenarioFlags flags_;
};

}  // namespace

std::unique_ptr<Command> bench_peers_command(const Context& context) { return std::make_unique<BenchPeersCommand>(context); }

}  // namespace catchsim::app
