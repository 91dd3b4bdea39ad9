// catchsim bench-report: how long a large campaign's report takes to build, and its peak memory.

#include "commands.hpp"

#include "../scenario_flags.hpp"

#include "catchsim/throws/stats.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <ostream>

extern char** environ;

namespace catchsim::app {
namespace {

namespace fs = std::filesystem;

struct ReportRun {
  double wall_s = 0.0;
  double peak_mb = 0.0;
};

/// `catchsim report DIR` as a child process of this very program, so that its wall time and peak
/// resident memory are the report's alone, not the synthesis's.
ReportRun time_report(const std::string& dir) {
  const std::string self = fs::read_symlink("/proc/self/exe").string();
  std::vector<std::string> args{self, "report", dir};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  const auto start = std::chrono::steady_clock::now();
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, self.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) throw InputError("bench-report: cannot start " + self + ": " + std::strerror(spawned));
  int status = 0;
  rusage usage{};
  if (wait4(pid, &status, 0, &usage) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw InputError("bench-report: catchsim report " + dir + " failed");
  ReportRun run;
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.peak_mb = static_cast<double>(usage.ru_maxrss) / 1024.0;  // Linux: kilobytes
  return run;
}

class BenchReportCommand final : public Command {
 public:
  explicit BenchReportCommand(const Context& context) : flags_(context) {}
  const char* name() const override { return "bench-report"; }
  const char* summary() const override {
    return "The report of a large campaign: its rows synthesised from a small real campaign (distinct indexes, the "
           "real throws and outcomes repeated), then `catchsim report` timed, with its peak resident memory.";
  }
  void define(Options& o) override {
    o.option("--throws", throws_, "throws of the synthesised campaign").range(1, 10000000).group("Benchmark");
    o.option("--from", from_, "a campaign directory to take the rows from")
        .shown_default("a campaign of --source-throws run in DIR/source")
        .group("Benchmark");
    o.option("--source-throws", source_throws_, "throws of the source campaign, when there is no --from")
        .range(1, 100000)
        .group("Benchmark");
    o.option("--runs", runs_, "times the report is built").range(1, 100).group("Benchmark");
    flags_.define(o, ScenarioFlags::kSimulation | ScenarioFlags::kDistribution);
    o.option("--dir", dir_, "scratch directory").group("Output");
  }
  int run(const Context& ctx, const Options& o) override {
    if (!from_.empty()) {
      std::error_code ec;
      const fs::path from = fs::weakly_canonical(from_, ec), dir = fs::weakly_canonical(dir_, ec);
      if (std::mismatch(dir.begin(), dir.end(), from.begin(), from.end()).first == dir.end())
        throw InputError("--from: " + shown_path(from_) + " is inside --dir " + shown_path(dir_) +
                         ", which bench-report clears before it writes");
    }
    make_scratch_dir(dir_, "bench-report");
    std::string source = from_;
    if (source.empty()) {
      source = (fs::path(dir_) / "source").string();
      ScenarioFlags::Setup setup = flags_.resolve(o);
      setup.scenario.campaign.throws = source_throws_;
      const ThrowDistribution distribution = flags_.distribution(setup);
      flags_.hash_inputs(setup);
      CampaignConfig config;
      config.scenario = setup.scenario;
      config.out_dir = source;
      run_campaign(setup.model, setup.description, distribution, config, nullptr).get();
    }
    Scenario manifest = read_manifest(source);
    const std::vector<TrialRecord> rows = read_results((fs::path(source) / "results.jsonl").string());
    if (rows.empty()) throw InputError((fs::path(source) / "results.jsonl").string() + ": no trials to repeat");
    // Every planner's rows of one source throw become throw i's rows, throw by throw in order.
    std::map<int, std::vector<const TrialRecord*>> by_index;
    for (const TrialRecord& r : rows) by_index[r.index].push_back(&r);
    std::vector<const std::vector<const TrialRecord*>*> throws;
    for (const auto& [index, list] : by_index) throws.push_back(&list);
    std::vector<TrialRecord> big;
    big.reserve(static_cast<std::size_t>(throws_) * throws.front()->size());
    for (int i = 0; i < throws_; ++i)
      for (const TrialRecord* r : *throws[static_cast<std::size_t>(i) % throws.size()]) {
        big.push_back(*r);
        big.back().index = i;
      }
    manifest.campaign.throws = throws_;
    manifest.campaign.shard_index = 0;
    manifest.campaign.shard_count = 1;
    const std::string campaign = (fs::path(dir_) / "campaign").string();
    const std::size_t records = big.size();
    write_campaign(campaign, manifest, std::move(big));

    std::vector<double> wall, peak;
    for (int k = 0; k < runs_; ++k) {
      const ReportRun run = time_report(campaign);
      wall.push_back(run.wall_s);
      peak.push_back(run.peak_mb);
      ctx.out << "run " << k + 1 << ": " << fmt(run.wall_s, "%.3f") << " s, peak RSS " << fmt(run.peak_mb, "%.1f")
              << " MB\n";
    }
    ctx.out << "report of " << throws_ << " throws (" << records << " trial rows, from " << rows.size()
            << " rows of " << source << "): median " << fmt(percentile(wall, 0.5), "%.3f") << " s, peak RSS max "
            << fmt(*std::max_element(peak.begin(), peak.end()), "%.1f") << " MB\n";
    return 0;
  }

 private:
  static std::string fmt(double v, const char* f) {
    char buf[32];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
  }

  int throws_ = 20000, source_throws_ = 40, runs_ = 3;
  std::string from_, dir_ = "bench-report";
  ScenarioFlags flags_;
};

}  // namespace

std::unique_ptr<Command> bench_report_command(const Context& context) {
  return std::make_unique<BenchReportCommand>(context);
}

}  // namespace catchsim::app
