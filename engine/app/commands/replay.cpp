// catchsim replay: re-simulate a recorded trial and compare, inspect, diff, or rerun its throw.

#include "commands.hpp"

#include "catchsim/planners/plugin.hpp"

#include "catchsim/record/messages.hpp"
#include "catchsim/record/replay_tools.hpp"
#include "catchsim/viz/camera_render.hpp"

#include <filesystem>
#include <optional>
#include <ostream>

namespace catchsim::app {
namespace {

class ReplayCommand final : public Command {
 public:
  const char* name() const override { return "replay"; }
  const char* summary() const override {
    return "Re-simulate a recorded trial and compare it with the recording (exit 3 on a mismatch, naming the first "
           "divergence); or --info, --diff, or rerun its throw with another --planner.";
  }
  void define(Options& o) override {
    o.positional("FILE", path_, "replay file (MCAP)").required();
    o.flag("--info", info_, "print a summary without simulating");
    o.option("--diff", diff_, "compare with another replay file (exit 3 when they differ)").excludes("--info");
    o.option("--planner", planner_, "rerun the recorded throw with this planner spec, all else as recorded")
        .excludes("--info")
        .excludes("--diff");
    o.option("--record", record_, "record the --planner rerun here").needs("--planner");
    o.flag("--salvage", salvage_, "read what is intact of a damaged or cut-short file");
    o.option("--plugin", plugins_, "a plug-in to load first, whose planners and controllers the replay or --planner "
                                   "names (repeatable)");
  }
  int run(const Context& ctx, const Options&) override {
    for (const std::string& p : plugins_) load_plugin(p);
    mcap::ReadOptions options;
    options.salvage = salvage_;
    const replay::Replay r = replay::read(path_, options);
    const std::string mesh_dir = ctx.assets + "/robot";
    if (info_) {
      print_replay_info(r, ctx.out);
      return 0;
    }
    if (!diff_.empty()) return diff_replays(r, replay::read(diff_, options), ctx.out) ? 0 : 3;
    if (!planner_.empty()) return what_if(ctx, r, mesh_dir);
    const VerifyReport report = verify_replay(r, mesh_dir, nullptr, thread_world_cameras);
    print_verify_report(r, report, ctx.out);
    return report.ok() ? 0 : 3;
  }

 private:
  /// What if another planner had caught the recorded throw, everything else as recorded?
  int what_if(const Context& ctx, const replay::Replay& r, const std::string& mesh_dir) const {
    ReplayInputs in = replay_inputs(r, mesh_dir);
    in.config.planner = planner_;
    std::optional<ReplayRecorder> recorder;
    const RecordedFlight* flight = in.recorded ? &*in.recorded : nullptr;
    std::error_code ec;
    if (!record_.empty() && std::filesystem::equivalent(record_, path_, ec))
      throw InputError("--record: " + record_ + " is the replay being read; the rerun is recorded beside it, not over it");
    if (!record_.empty()) recorder.emplace(record_, in.model, in.description, in.config, in.ball_throw, flight);
    TrialObserver* watch = recorder ? &*recorder : nullptr;
    const TrialResult res = flight != nullptr ? run_trial(in.model, in.description, in.config, *flight, watch)
                                              : run_trial(in.model, in.description, in.config, in.ball_throw, watch);
    const std::optional<TrialSummary> recorded = recorded_outcome(r);
    ctx.out << "recorded: " << r.header.planner << " -> " << (recorded ? to_string(recorded->outcome) : "(no outcome)") << "\n";
    print_trial(ctx.out, res, in.ball_throw, in.config, false, flight);
    if (recorder) ctx.err << "catchsim: recorded " << record_ << "\n";
    return 0;
  }

  std::string path_, diff_, planner_, record_;
  std::vector<std::string> plugins_;
  bool info_ = false, salvage_ = false;
};

}  // namespace

std::unique_ptr<Command> replay_command(const Context&) { return std::make_unique<ReplayCommand>(); }

}  // namespace catchsim::app
