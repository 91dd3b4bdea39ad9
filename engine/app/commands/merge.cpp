// catchsim merge: join a campaign's shards.

#include "commands.hpp"

#include "catchsim/experiments/campaign.hpp"
#include "catchsim/experiments/sweep.hpp"

#include <filesystem>

namespace catchsim::app {
namespace {

class MergeCommand final : public Command {
 public:
  const char* name() const override { return "merge"; }
  const char* summary() const override {
    return "Join the output directories of a campaign's shards, checking that they are shards of one campaign and "
           "that every trial index is present exactly once for every planner; of a sweep's shards, point by point.";
  }
  void define(Options& o) override {
    o.option("--out", out_, "merged output directory (new)").required();
    o.positional("SHARD_DIR", shards_, "shard output directories").required();
  }
  int run(const Context& ctx, const Options&) override {
    std::error_code ec;
    if (std::filesystem::exists(std::filesystem::path(shards_.front()) / "sweep.json", ec))
      print_sweep_summary(merge_sweeps(shards_, out_), ctx.out);
    else
      print_campaign_summary(merge_campaigns(shards_, out_), ctx.out);
    return 0;
  }

 private:
  std::string out_;
  std::vector<std::string> shards_;
};

}  // namespace

std::unique_ptr<Command> merge_command(const Context&) { return std::make_unique<MergeCommand>(); }

}  // namespace catchsim::app
