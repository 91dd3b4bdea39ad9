// catchsim plot: a recorded trial's joint tracking (the paper's Fig. 6 and 7).

#include "commands.hpp"

#include "catchsim/viz/report.hpp"

#include <filesystem>
#include <ostream>

namespace catchsim::app {
namespace {

class PlotCommand final : public Command {
 public:
  const char* name() const override { return "plot"; }
  const char* summary() const override {
    return "Plot a recorded trial's desired against actual joint positions (the paper's Fig. 6 and 7) as PNG.";
  }
  void define(Options& o) override {
    o.positional("REPLAY", replay_, "replay file").required();
    o.option("--out", out_, "PNG to write").shown_default("the replay's name with -joints.png");
  }
  int run(const Context& ctx, const Options&) override {
    const replay::Replay rec = replay::read(replay_);
    const std::filesystem::path p(replay_);
    const std::string out = out_.empty() ? (p.parent_path() / (p.stem().string() + "-joints.png")).string() : out_;
    write_png(joint_tracking_plot(rec), out);
    ctx.out << "plot " << out << "\n";
    return 0;
  }

 private:
  std::string replay_, out_;
};

}  // namespace

std::unique_ptr<Command> plot_command(const Context&) { return std::make_unique<PlotCommand>(); }

}  // namespace catchsim::app
