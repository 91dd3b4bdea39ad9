// catchsim throws: what a distribution draws, before a campaign runs it.

#include "commands.hpp"

#include "../scenario_flags.hpp"

#include "catchsim/recordings/recording_ros2.hpp"
#include "catchsim/throws/throws_csv.hpp"
#include "catchsim/sim/synthetic_recording.hpp"

#include <algorithm>

namespace catchsim::app {
namespace {

class ThrowsCommand final : public Command {
 public:
  explicit ThrowsCommand(const Context& context) : flags_(context) {}
  const char* name() const override { return "throws"; }
  const char* summary() const override {
    return "Sample a throw distribution and print its statistics (speed, flight time, release and arrival spread); "
           "optionally write the throws as the CSV bench-planners --throws-file reads, or as motion-capture "
           "recordings (CSV or a ROS 2 bag) of what a campaign's motion capture would see of them.";
  }
  void define(Options& o) override {
    o.option("--throws", throws_, "throws to sample").range(1, 100000000).group("Throws");
    flags_.define(o, ScenarioFlags::kSimulation | ScenarioFlags::kDistribution);
    o.option("--out", out_, "write the throws here, as --format says").group("Output");
    o.option("--format", format_, "what --out holds: throws (index,px,py,pz,vx,vy,vz,aim_x,aim_y,aim_z,flight_time, "
                                  "for bench-planners --throws-file); csv or ros2-mcap (a motion-capture recording: "
                                  "each throw as trial INDEX's motion capture samples it, with the profile's rate, "
                                  "noise, dropouts and ghosts, until the ball lands; throw i starts at i * --spacing s; "
                                  "the bag's topic /ball holds geometry_msgs/msg/PointStamped in frame world)")
        .choices({"throws", "csv", "ros2-mcap"})
        .needs("--out")
        .group("Output");
    o.option("--spacing", spacing_, "recordings: seconds between one throw's release and the next's")
        .range(0.1, 1e6)
        .group("Output");
  }
  int run(const Context& ctx, const Options& o) override {
    ScenarioFlags::Setup setup = flags_.resolve(o);
    const ThrowDistribution d = flags_.distribution(setup);
    const std::uint64_t seed = setup.scenario.campaign.seed;
    TrialConfig config = setup.scenario.trial;
    config.seed = seed;
    const bool recording = !out_.empty() && format_ != "throws";
    if (recording && !(spacing_ > config.max_time))
      throw InputError("--spacing: must exceed the trial's max_time (" + format_value(config.max_time) +
                       " s) so that throws do not overlap, got " + format_value(spacing_));
    // A recording's writers take every sample at once (a bag's stamps are checked before it is
    // created): held within a budget, refused from the first throw's count before anything is done.
    constexpr std::uint64_t kBudget = 2ull << 30;
    const std::uint64_t most = kBudget / sizeof(RecordedSample);
    auto throw_samples = [&](int i) {
      config.index = static_cast<std::uint64_t>(i);
      return synthetic_recording(resolve_throw(d, seed, config.index).release, config, spacing_ * i, i);
    };
    const auto too_many = [&](std::uint64_t expected) {
      return InputError("--throws: " + std::to_string(throws_) + " throws make about " + std::to_string(expected) +
                        " samples, above the 2 GiB a recording may hold here (" + std::to_string(most) +
                        " samples); write fewer throws to each recording");
    };
    if (recording) {
      const std::uint64_t expected =
          std::max<std::uint64_t>(throw_samples(0).size(), 1) * static_cast<std::uint64_t>(throws_);
      if (expected > most) throw too_many(expected);
    }
    print_throw_statistics(d, throw_statistics(d, seed, throws_), seed, ctx.out);
    if (out_.empty()) return 0;
    if (format_ == "throws") {
      write_throws_csv(out_, d, seed, throws_);
      return 0;
    }
    std::vector<RecordedSample> samples;
    for (int i = 0; i < throws_; ++i) {
      const std::vector<RecordedSample> one = throw_samples(i);
      if (samples.size() + one.size() > most) throw too_many(samples.size() + one.size());
      samples.insert(samples.end(), one.begin(), one.end());
    }
    if (format_ == "csv") write_recording_csv(out_, samples);
    else write_recording_ros2(out_, samples, Ros2WriteOptions{});
    ctx.err << "catchsim: wrote " << samples.size() << " samples of " << throws_ << " throws to " << out_ << "\n";
    return 0;
  }

 private:
  int throws_ = 1000;
  std::string out_, format_ = "throws";
  double spacing_ = 5.0;
  ScenarioFlags flags_;
};

}  // namespace

std::unique_ptr<Command> throws_command(const Context& context) { return std::make_unique<ThrowsCommand>(context); }

}  // namespace catchsim::app
