// catchsim plot: a recorded trial's joint tracking (the paper's Fig. 6 and 7) as PNG, SVG, PDF and CSV.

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
    return "Plot a recorded trial's desired against actual joint positions with the tracking error and the catch time "
           "(the paper's Fig. 6 and 7) as PNG, SVG and PDF, with its data as CSV.";
  }
  void define(Options& o) override {
    o.positional("REPLAY", replay_, "replay file").required();
    o.option("--out", out_, "PNG to write; the .svg, .pdf and .csv go beside it")
        .shown_default("the replay's name with -joints.png");
  }
  int run(const Context& ctx, const Options&) override {
    const replay::Replay rec = replay::read(replay_);
    const std::filesystem::path p(replay_);
    const std::string out = out_.empty() ? (p.parent_path() / (p.stem().string() + "-joints.png")).string() : out_;
    const std::filesystem::path o(out);
    // The other formats take the PNG's name, whatever its extension.
    const std::string stem = (o.extension() == ".png" ? o.parent_path() / o.stem() : o).string();
    write_figure(joint_tracking_figure(rec), stem);
    ctx.out << "plot " << stem << ".png (.svg, .pdf, .csv)\n";
    return 0;
  }

 private:
  std::string replay_, out_;
};

}  // namespace

std::unique_ptr<Command> plot_command(const Context&) { return std::make_unique<PlotCommand>(); }

}  // namespace catchsim::app
