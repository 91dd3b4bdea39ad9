// catchsim golden: the golden replays, checked or re-recorded.

#include "commands.hpp"

#include "catchsim/record/replay_tools.hpp"

#include <algorithm>
#include <filesystem>
#include <ostream>

namespace catchsim::app {
namespace {

class GoldenCommand final : public Command {
 public:
  explicit GoldenCommand(const Context& context) : dir_(context.data + "/golden") {}
  const char* name() const override { return "golden"; }
  const char* summary() const override {
    return "Check that every golden replay (cases.json in the golden directory) was recorded from its case and "
           "reproduces; --update re-records them.";
  }
  void define(Options& o) override {
    o.flag("--update", update_, "re-record every case (after an intended behaviour change)");
    o.option("--case", only_, "only this case (repeat for several), to check or --update");
    o.option("--dir", dir_, "golden directory").shown_default("share/catchsim/golden beside the program");
  }
  int run(const Context& ctx, const Options&) override {
    const RobotModel model = load_robot_model(ctx.assets + "/robot/ur10_ridgeback.json");
    const RobotDescription description = load_robot_description(ctx.assets + "/robot/ur10_ridgeback.urdf");
    std::vector<GoldenCase> cases = load_golden_cases(dir_ + "/cases.json", golden_defaults(ctx.assets), model, ctx.assets);
    if (!only_.empty()) {
      for (const std::string& name : only_)
        if (std::none_of(cases.begin(), cases.end(), [&](const GoldenCase& g) { return g.name == name; }))
          throw InputError("--case: no case named '" + name + "' in " + dir_ + "/cases.json");
      cases.erase(std::remove_if(cases.begin(), cases.end(),
                                 [&](const GoldenCase& g) {
                                   return std::find(only_.begin(), only_.end(), g.name) == only_.end();
                                 }),
                  cases.end());
    }
    if (update_) {
      std::filesystem::create_directories(dir_);
      ctx.out << "golden replays in " << dir_ << ":\n";
      update_golden(cases, model, description, dir_, ctx.assets + "/robot", ctx.out);
      return 0;
    }
    int failed = 0;
    for (const GoldenCase& g : cases) {
      const replay::Replay r = replay::read(dir_ + "/" + g.name + ".mcap");
      // The recording must be of its case as cases.json says it now, before it is re-simulated.
      const fields::Flat recorded = fields::flatten(
          fields::of(trial_config_from_json(r.header.config_json, r.path + ": catchsim.header config")));
      if (const auto d = fields::first_difference(fields::flatten(fields::of(g.config)), recorded)) {
        ctx.out << "golden " << g.name << ": recorded with " << d->path << " = " << d->b << ", the case says " << d->a
                << " (golden --update re-records it)\n";
        ++failed;
        continue;
      }
      const VerifyReport report = verify_replay(r, ctx.assets + "/robot", &description);
      failed += !report.ok();
      print_verify_report(r, report, ctx.out);
    }
    ctx.out << "golden: " << cases.size() - static_cast<std::size_t>(failed) << " of " << cases.size()
            << " replays reproduce\n";
    return failed > 0 ? 3 : 0;
  }

 private:
  std::string dir_;
  std::vector<std::string> only_;
  bool update_ = false;
};

}  // namespace

std::unique_ptr<Command> golden_command(const Context& context) { return std::make_unique<GoldenCommand>(context); }

}  // namespace catchsim::app
