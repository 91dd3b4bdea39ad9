// catchsim thumbnail: a picture of a recorded trial.

#include "commands.hpp"

#include "catchsim/viz/thumbnail.hpp"

#include <filesystem>
#include <ostream>

namespace catchsim::app {
namespace {

class ThumbnailCommand final : public Command {
 public:
  const char* name() const override { return "thumbnail"; }
  const char* summary() const override {
    return "Render a PNG of a recorded trial at the moment that explains its outcome (or --at catch|TIME): robot, cup, "
           "ball, observed, true and predicted trajectories, planned catch point, with a time stamp and a legend. "
           "Headless, through EGL.";
  }
  void define(Options& o) override {
    o.positional("REPLAY", replay_, "replay file").required();
    o.option("--out", out_, "PNG to write").shown_default("the replay's name with .png");
    o.option("--at", at_, "'outcome' (after the bounce for bounced_out, the rim contact for hit_rim, the "
                          "closest approach for missed, the ball at the cup's mouth for caught), 'catch' (the closest "
                          "approach) or a time in seconds after release, within the recording");
    o.option("--width", width_, "pixels").range(16, 4096);
    o.option("--height", height_, "pixels").range(16, 4096);
  }
  int run(const Context& ctx, const Options&) override {
    const replay::Replay rec = replay::read(replay_);
    const ReplayInputs in = replay_inputs(rec, ctx.assets + "/robot");
    const TrialTrace trace = trace_of(rec, in.config);
    const double at = parse_moment(trace, in.model, in.description, at_);
    const auto renderer = make_renderer();
    const std::string out = out_.empty() ? std::filesystem::path(replay_).replace_extension(".png").string() : out_;
    write_png(thumbnail(*renderer, trace, in.model, in.description, at, width_, height_), out);
    ctx.out << "thumbnail " << out << " (" << renderer->description() << ")\n";
    return 0;
  }

 private:
  std::string replay_, out_, at_ = "outcome";
  int width_ = 320, height_ = 240;
};

}  // namespace

std::unique_ptr<Command> thumbnail_command(const Context&) { return std::make_unique<ThumbnailCommand>(); }

}  // namespace catchsim::app
