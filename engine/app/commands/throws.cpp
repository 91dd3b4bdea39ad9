// catchsim throws: what a distribution draws, before a campaign runs it.

#include "commands.hpp"

#include "../scenario_flags.hpp"

#include "catchsim/experiments/throws_csv.hpp"

namespace catchsim::app {
namespace {

class ThrowsCommand final : public Command {
 public:
  explicit ThrowsCommand(const Context& context) : flags_(context) {}
  const char* name() const override { return "throws"; }
  const char* summary() const override {
    return "Sample a throw distribution and print its statistics (speed, flight time, release and arrival spread); "
           "optionally write the throws as the CSV bench-planners --throws-file reads.";
  }
  void define(Options& o) override {
    o.option("--throws", throws_, "throws to sample").range(1, 100000000).group("Throws");
    flags_.define(o, ScenarioFlags::kRobot | ScenarioFlags::kDistribution);
    o.option("--out", out_, "write index,px,py,pz,vx,vy,vz,aim_x,aim_y,aim_z,flight_time to this CSV").group("Output");
  }
  int run(const Context& ctx, const Options& o) override {
    ScenarioFlags::Setup setup = flags_.resolve(o);
    const ThrowDistribution d = flags_.distribution(setup);
    const std::uint64_t seed = setup.scenario.campaign.seed;
    print_throw_statistics(d, throw_statistics(d, seed, throws_), seed, ctx.out);
    if (!out_.empty()) write_throws_csv(out_, d, seed, throws_);
    return 0;
  }

 private:
  int throws_ = 1000;
  std::string out_;
  ScenarioFlags flags_;
};

}  // namespace

std::unique_ptr<Command> throws_command(const Context& context) { return std::make_unique<ThrowsCommand>(context); }

}  // namespace catchsim::app
