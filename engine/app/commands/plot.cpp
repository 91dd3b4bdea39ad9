// catchsim plot: a recorded trial's joint tracking (the paper's Fig. 6 and 7) as PNG, SVG, PDF and CSV.

#include "commands.hpp"

#include "catchsim/viz/trial_figure.hpp"

#include <filesystem>
#include <ostream>

namespace catchsim::app {
namespace {

/// A figure is four files: it may replace an earlier figure's, not a device (plot --out /dev/null
/// once wrote /dev/null.svg beside it) nor another file of the same name (--out c/summary.png would
/// have replaced a campaign's summary.csv).
void refuse_foreign_targets(const std::string& out, const std::string& stem) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const bool earlier_figure = fs::is_regular_file(stem + ".png", ec);
  for (const std::string& path : {out, stem + ".png", stem + ".svg", stem + ".pdf", stem + ".csv"}) {
    const fs::file_status st = fs::status(path, ec);
    if (!fs::exists(st)) continue;
    if (!fs::is_regular_file(st))
      throw InputError("--out: " + shown_path(path) + " is not a regular file (a directory or a device); the figure's "
                       "files go beside it as " + stem + ".png, .svg, .pdf and .csv");
    if (path != out && !earlier_figure)
      throw InputError("--out: the figure would replace " + path + ", which is no figure's (there is no " + stem +
                       ".png beside it); choose another name");
  }
}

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
    refuse_foreign_targets(out, stem);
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
