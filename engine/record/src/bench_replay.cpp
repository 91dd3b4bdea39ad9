#include "catchsim/record/bench_replay.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <ostream>

#include "catchsim/record/replay_tools.hpp"

namespace catchsim {

ReplayBenchReport run_bench_replay(const RobotModel& model, const RobotDescription& description,
                                   const ThrowDistribution& distribution, const TrialConfig& config, int trials,
                                   const std::string& dir, const std::string& mesh_dir) {
  if (trials < 1) throw InputError("bench-replay: --trials must be >= 1, got " + std::to_string(trials));
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw_file_error(dir + ": cannot create", ec.value());
  using Clock = std::chrono::steady_clock;
  auto seconds = [](Clock::time_point a) { return std::chrono::duration<double>(Clock::now() - a).count(); };
  ReplayBenchReport r;
  r.trials = trials;
  {
    const std::string path = dir + "/bench-empty.mcap";
    {
      ReplayRecorder empty(path, model, description, config, resolve_throw(distribution, config.seed, 0).release);
      empty.finish(TrialResult{});
    }
    r.fixed_bytes = static_cast<double>(std::filesystem::file_size(path));
    std::filesystem::remove(path, ec);
  }
  for (int i = 0; i < trials; ++i) {
    TrialConfig c = config;
    c.index = static_cast<std::uint64_t>(i);
    const Throw t = resolve_throw(distribution, c.seed, c.index).release;
    const std::string path = dir + "/bench-" + std::to_string(i) + ".mcap";

    Clock::time_point start = Clock::now();
    const TrialResult plain = run_trial(model, description, c, t);
    r.plain_s += seconds(start);
    r.simulated_s += plain.end_time;

    start = Clock::now();
    {
      ReplayRecorder recorder(path, model, description, c, t);
      run_trial(model, description, c, t, &recorder);
    }
    r.recorded_s += seconds(start);
    const double bytes = static_cast<double>(std::filesystem::file_size(path));
    r.bytes += bytes;
    r.max_bytes = std::max(r.max_bytes, bytes);
    r.max_bytes_per_simulated_s = std::max(r.max_bytes_per_simulated_s, (bytes - r.fixed_bytes) / plain.end_time);

    start = Clock::now();
    const VerifyReport v = verify_replay(replay::read(path), mesh_dir, &description);
    r.verify_s += seconds(start);
    r.mismatches += !v.ok();
    std::filesystem::remove(path, ec);
  }
  return r;
}

void print_bench_replay(const ReplayBenchReport& r, std::ostream& out) {
  char buf[256];
  const double n = r.trials;
  std::snprintf(buf, sizeof buf, "bench-replay: %d trials, %.2f s simulated per trial on average\n", r.trials,
                r.simulated_s / n);
  out << buf;
  std::snprintf(buf, sizeof buf, "  trial alone          %8.2f ms per trial\n", 1e3 * r.plain_s / n);
  out << buf;
  std::snprintf(buf, sizeof buf, "  trial recorded       %8.2f ms per trial  (+%.1f %%, target <= 10 %%)\n",
                1e3 * r.recorded_s / n, 100.0 * (r.recorded_s / r.plain_s - 1.0));
  out << buf;
  std::snprintf(buf, sizeof buf,
                "  read + verify        %8.2f ms per trial  (%.2fx the trial alone, target: the speed of the trial)\n",
                1e3 * r.verify_s / n, r.verify_s / r.plain_s);
  out << buf;
  std::snprintf(buf, sizeof buf,
                "  replay size          mean %.0f KB, max %.0f KB; %.0f KB in every file and at most %.0f KB per simulated "
                "second, so a 2 s trial takes <= %.0f KB (target <= 300 KB)\n",
                r.bytes / n / 1e3, r.max_bytes / 1e3, r.fixed_bytes / 1e3, r.max_bytes_per_simulated_s / 1e3,
                (r.fixed_bytes + 2.0 * r.max_bytes_per_simulated_s) / 1e3);
  out << buf;
  std::snprintf(buf, sizeof buf, "  verification mismatches: %d\n", r.mismatches);
  out << buf;
}

}  // namespace catchsim
