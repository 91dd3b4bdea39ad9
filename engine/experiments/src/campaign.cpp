#include "catchsim/experiments/campaign.hpp"


#include "catchsim/planners/planner.hpp"

#include <fcntl.h>
#include <nlohmann/json.hpp>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <ostream>
#include <set>
#include <sstream>
#include <thread>

namespace catchsim {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// One campaign per output directory at a time: two writing one results.jsonl would run trials
/// twice. An flock, so a killed campaign leaves no stale lock behind.
class DirectoryLock {
 public:
  explicit DirectoryLock(const fs::path& dir) {
    const std::string path = (dir / ".lock").string();
    fd_ = ::open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
    if (fd_ < 0) throw InputError(path + ": cannot create the campaign lock: " + std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      throw InputError(dir.string() + ": another catchsim campaign is running in this directory");
    }
  }
  ~DirectoryLock() { ::close(fd_); }
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  int fd_ = -1;
};

json manifest_of(const ThrowDistribution& d, const CampaignConfig& c) {
  return {{"format", "catchsim-campaign-1"},
          {"distribution", d.name},
          {"distribution_file", d.source},
          {"throws", c.throws},
          {"planners", c.planners},
          {"seed", c.seed},
          {"mocap", {{"rate_hz", c.trial.mocap.rate_hz}, {"noise_sigma", c.trial.mocap.noise_sigma},
                     {"latency", c.trial.mocap.latency}, {"dropout", c.trial.mocap.dropout},
                     {"bias", {c.trial.mocap.bias_W.x(), c.trial.mocap.bias_W.y(), c.trial.mocap.bias_W.z()}}}},
          {"drag", c.trial.world.ball.drag},
          {"estimator", to_string(c.trial.estimator.model)},
          {"plan_latency", c.trial.plan_latency},
          {"shard", std::to_string(c.shard_index) + "/" + std::to_string(c.shard_count)}};
}

std::string record_line(const TrialRecord& r, const ResolvedThrow& t) {
  const json j = {{"index", r.index},
                  {"planner", r.planner},
                  {"outcome", r.outcome},
                  {"catch_time", r.catch_time},
                  {"closest_distance", r.closest_distance},
                  {"plans", r.plans},
                  {"mean_plan_ms", r.mean_plan_ms},
                  {"max_plan_ms", r.max_plan_ms},
                  {"cost", r.cost},
                  {"throw", {{"p", {t.release.p.x(), t.release.p.y(), t.release.p.z()}},
                             {"v", {t.release.v.x(), t.release.v.y(), t.release.v.z()}},
                             {"flight_time", t.flight_time}}}};
  return j.dump() + "\n";
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double rank = std::ceil(p * static_cast<double>(v.size()));
  return v[static_cast<std::size_t>(std::clamp(rank, 1.0, static_cast<double>(v.size()))) - 1];
}

}  // namespace

std::vector<TrialRecord> read_results(const std::string& path) {
  std::vector<TrialRecord> out;
  std::ifstream in(path);
  if (!in) return out;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    json j;
    try {
      j = json::parse(line);
      TrialRecord r;
      r.index = j.at("index").get<int>();
      r.planner = j.at("planner").get<std::string>();
      r.outcome = j.at("outcome").get<std::string>();
      r.catch_time = j.at("catch_time").get<double>();
      r.closest_distance = j.at("closest_distance").get<double>();
      r.plans = j.at("plans").get<int>();
      r.mean_plan_ms = j.at("mean_plan_ms").get<double>();
      r.max_plan_ms = j.at("max_plan_ms").get<double>();
      r.cost = j.at("cost").get<double>();
      out.push_back(r);
    } catch (const json::exception& e) {
      // A line cut short by a kill is the last one; anything else is damage to report.
      if (in.peek() == EOF) break;
      throw InputError(path + ":" + std::to_string(line_no) + ": unreadable result line: " + e.what());
    }
  }
  return out;
}

CampaignSummary summarize_results(const std::vector<TrialRecord>& records, const std::vector<std::string>& planners) {
  CampaignSummary s;
  std::set<int> indices;
  std::map<std::pair<std::string, int>, bool> caught;
  for (const std::string& p : planners) {
    PlannerSummary ps;
    ps.planner = p;
    std::vector<double> ms;
    double cost_sum = 0.0;
    for (const TrialRecord& r : records) {
      if (r.planner != p) continue;
      ++ps.trials;
      indices.insert(r.index);
      const bool ok = r.outcome == "caught";
      ps.caught += ok;
      caught[{p, r.index}] = ok;
      if (!ok) ++ps.reasons[r.outcome];
      if (ok) cost_sum += r.cost;
      if (r.plans > 0) ms.push_back(r.mean_plan_ms);
    }
    if (ps.trials > 0) {
      const double n = ps.trials, phat = ps.caught / n, z = 1.959963984540054;
      ps.rate = phat;
      const double denom = 1 + z * z / n;
      const double centre = (phat + z * z / (2 * n)) / denom;
      const double half = z * std::sqrt(phat * (1 - phat) / n + z * z / (4 * n * n)) / denom;
      ps.ci_low = std::max(0.0, centre - half);
      ps.ci_high = std::min(1.0, centre + half);
    }
    double sum = 0;
    for (double x : ms) sum += x;
    ps.plan_ms_mean = ms.empty() ? 0.0 : sum / static_cast<double>(ms.size());
    ps.plan_ms_p50 = percentile(ms, 0.5);
    ps.plan_ms_p99 = percentile(ms, 0.99);
    ps.cost_mean = ps.caught > 0 ? cost_sum / ps.caught : 0.0;
    s.planners.push_back(ps);
  }
  s.throws = static_cast<int>(indices.size());
  if (planners.size() >= 2) {
    for (int i : indices) {
      const auto a = caught.find({planners[0], i}), b = caught.find({planners[1], i});
      if (a == caught.end() || b == caught.end()) continue;
      s.both += a->second && b->second;
      s.only_first += a->second && !b->second;
      s.only_second += !a->second && b->second;
    }
  }
  return s;
}

CampaignSummary run_campaign(const RobotModel& model, const RobotDescription& description,
                             const ThrowDistribution& distribution, const CampaignConfig& config,
                             std::ostream* progress, const std::vector<ObserverFactory>& observer_factories) {
  // Everything that can be wrong is checked before the first trial.
  if (config.throws < 1) throw InputError("campaign: --throws must be >= 1, got " + std::to_string(config.throws));
  if (config.planners.empty()) throw InputError("campaign: at least one --planner is needed");
  if (config.jobs < 0) throw InputError("campaign: --jobs must be >= 0, got " + std::to_string(config.jobs));
  if (config.shard_count < 1 || config.shard_index < 0 || config.shard_index >= config.shard_count)
    throw InputError("campaign: shard " + std::to_string(config.shard_index) + "/" + std::to_string(config.shard_count) +
                     " is not one of 0..N-1 of N");
  for (const std::string& p : config.planners) make_planner(p.rfind("oracle:", 0) == 0 ? p.substr(7) : p, model);
  config.trial.validate();
  const json manifest = manifest_of(distribution, config);
  const fs::path dir = config.out_dir;
  const fs::path results_path = dir / "results.jsonl", manifest_path = dir / "manifest.json";
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError(dir.string() + ": cannot create the output directory: " + ec.message());
  const DirectoryLock dir_lock(dir);
  std::set<std::pair<int, std::string>> done;
  if (fs::exists(results_path)) {
    if (!config.resume)
      throw InputError(results_path.string() + " exists: pass --resume to continue that campaign, or another --out");
    std::ifstream mf(manifest_path);
    json old;
    try {
      old = json::parse(mf);
    } catch (const json::exception&) {
      throw InputError(manifest_path.string() + ": missing or unreadable; cannot resume");
    }
    if (old != manifest)
      throw InputError(manifest_path.string() + ": the campaign there was run with other settings; cannot resume it with these");
    // Drop a line cut short by a kill, so that appending starts on a line boundary.
    std::string text;
    {
      std::ifstream in(results_path, std::ios::binary);
      std::stringstream ss;
      ss << in.rdbuf();
      text = ss.str();
    }
    const auto last_newline = text.find_last_of('\n');
    const std::size_t keep = last_newline == std::string::npos ? 0 : last_newline + 1;
    if (keep != text.size()) fs::resize_file(results_path, keep);
    for (const TrialRecord& r : read_results(results_path.string())) done.insert({r.index, r.planner});
  } else {
    std::ofstream mf(manifest_path);
    mf << manifest.dump(2) << "\n";
    if (!mf.flush()) throw InputError(manifest_path.string() + ": cannot write");
  }
  std::FILE* out = std::fopen(results_path.string().c_str(), "ab");
  if (out == nullptr) throw InputError(results_path.string() + ": cannot open for writing");

  struct Item {
    int index;
    std::string planner;
  };
  std::vector<Item> items;
  for (int i = config.shard_index; i < config.throws; i += config.shard_count)
    for (const std::string& p : config.planners)
      if (!done.count({i, p})) items.push_back({i, p});

  const int jobs = config.jobs > 0 ? config.jobs : std::max(1u, std::thread::hardware_concurrency());
  std::atomic<std::size_t> next{0};
  std::mutex write_mutex;
  std::atomic<int> finished{0};
  std::map<std::string, std::pair<int, int>> tally;  // per planner: caught, run (under write_mutex)
  std::string error;
  const auto start = std::chrono::steady_clock::now();
  auto last_report = start;
  const auto report_every = config.progress_style == ProgressStyle::Bar ? std::chrono::milliseconds(200)
                                                                        : std::chrono::milliseconds(2000);
  auto snapshot = [&](std::chrono::steady_clock::time_point now) {  // under write_mutex
    ProgressSnapshot snap;
    snap.done = static_cast<std::size_t>(finished.load());
    snap.total = items.size();
    snap.elapsed_s = std::chrono::duration<double>(now - start).count();
    snap.tally = tally;
    return snap;
  };
  auto worker = [&]() {
    for (std::size_t k = next++; k < items.size(); k = next++) {
      const Item& item = items[k];
      const ResolvedThrow t = resolve_throw(distribution, config.seed, static_cast<std::uint64_t>(item.index));
      TrialConfig tc = config.trial;
      tc.oracle = item.planner.rfind("oracle:", 0) == 0;
      tc.planner = tc.oracle ? item.planner.substr(7) : item.planner;
      tc.seed = config.seed;
      tc.index = static_cast<std::uint64_t>(item.index);
      TrialRecord r;
      r.index = item.index;
      r.planner = item.planner;
      TrialResult res;
      {
        const CampaignTrial spec{item.index, item.planner, tc, t};
        std::vector<std::unique_ptr<TrialObserver>> owned;
        std::vector<TrialObserver*> observers;
        for (const ObserverFactory& make : observer_factories)
          if (std::unique_ptr<TrialObserver> o = make(spec)) {
            observers.push_back(o.get());
            owned.push_back(std::move(o));
          }
        TrialObservers all(observers);
        res = run_trial(model, description, tc, t.release, observers.empty() ? nullptr : &all);
      }
      r.outcome = to_string(res.outcome);
      r.catch_time = res.catch_time;
      r.closest_distance = res.closest_distance;
      r.plans = res.plans;
      r.mean_plan_ms = res.mean_plan_ms;
      r.max_plan_ms = res.max_plan_ms;
      r.cost = res.cost;
      const std::string line = record_line(r, t);
      const std::lock_guard<std::mutex> lock(write_mutex);
      if (std::fwrite(line.data(), 1, line.size(), out) != line.size() || std::fflush(out) != 0) {
        if (error.empty()) error = results_path.string() + ": write failed (disk full or read-only?)";
        next = items.size();
        return;
      }
      ++finished;
      auto& [caught_n, run_n] = tally[item.planner];
      caught_n += res.outcome == Outcome::Caught;
      ++run_n;
      const auto now = std::chrono::steady_clock::now();
      if (progress != nullptr && now - last_report > report_every) {
        last_report = now;
        *progress << format_progress(snapshot(now), config.progress_style) << std::flush;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < jobs; ++j) pool.emplace_back(worker);
  for (std::thread& th : pool) th.join();
  std::fclose(out);
  if (progress != nullptr && !items.empty()) {  // the final state, whatever the last report showed
    *progress << format_progress(snapshot(std::chrono::steady_clock::now()), config.progress_style);
    if (config.progress_style == ProgressStyle::Bar) *progress << "\n";
    *progress << std::flush;
  }
  if (!error.empty()) throw InputError(error + "; completed trials are kept, rerun with --resume");
  const std::vector<TrialRecord> records = read_results(results_path.string());
  const CampaignSummary summary = summarize_results(records, config.planners);
  write_campaign_summary(summary, config.out_dir);
  return summary;
}

std::string format_progress(const ProgressSnapshot& s, ProgressStyle style, int width) {
  const double rate = s.elapsed_s > 0.0 ? static_cast<double>(s.done) / s.elapsed_s : 0.0;
  const double left = static_cast<double>(s.total - std::min(s.done, s.total));
  char eta[32] = "--";
  if (rate > 0.0) {
    const long secs = std::lround(left / rate);
    if (secs >= 60) std::snprintf(eta, sizeof eta, "%ldm%02lds", secs / 60, secs % 60);
    else std::snprintf(eta, sizeof eta, "%lds", secs);
  }
  char counts[96];
  std::snprintf(counts, sizeof counts, "%zu/%zu trials, %.1f trials/s, ETA %s", s.done, s.total, rate, eta);
  std::string rates;
  for (const auto& [name, c] : s.tally) {
    char buf[160];
    std::snprintf(buf, sizeof buf, " %s %.1f%%", name.c_str(), c.second > 0 ? 100.0 * c.first / c.second : 0.0);
    rates += buf;
  }
  if (style == ProgressStyle::Lines) return "campaign: " + std::string(counts) + ";" + rates + "\n";
  const double fraction = s.total > 0 ? static_cast<double>(s.done) / static_cast<double>(s.total) : 1.0;
  const int filled = static_cast<int>(std::floor(fraction * width));
  std::string bar = "\r[" + std::string(static_cast<std::size_t>(filled), '#') +
                    std::string(static_cast<std::size_t>(width - filled), '.') + "] ";
  char pct[16];
  std::snprintf(pct, sizeof pct, "%3.0f%% ", 100.0 * fraction);
  return bar + pct + counts + " |" + rates + "\x1b[K";
}

namespace {

std::string file_stem(int index, const std::string& planner) {
  std::string slug;
  for (char c : planner) slug += (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_') ? c : '_';
  char idx[16];
  std::snprintf(idx, sizeof idx, "%06d", index);
  return std::string(idx) + "-" + slug;
}

}  // namespace

std::string thumbnail_path(const std::string& out_dir, int index, const std::string& planner) {
  return (fs::path(out_dir) / "thumbnails" / (file_stem(index, planner) + ".png")).string();
}

std::string replay_path(const std::string& out_dir, int index, const std::string& planner) {
  return (fs::path(out_dir) / "replays" / (file_stem(index, planner) + ".mcap")).string();
}

void parse_shard(const std::string& text, int& index, int& count) {
  const auto slash = text.find('/');
  auto to_int = [&](const std::string& s, int& out) {
    char* end = nullptr;
    const long v = std::strtol(s.c_str(), &end, 10);
    if (s.empty() || end != s.c_str() + s.size() || v < 0 || v > 1000000) return false;
    out = static_cast<int>(v);
    return true;
  };
  std::string first = slash == std::string::npos ? "" : text.substr(0, slash);
  if (first == "auto") {
    const char* env = std::getenv("SLURM_ARRAY_TASK_ID");
    if (env == nullptr) env = std::getenv("JOB_COMPLETION_INDEX");
    if (env == nullptr)
      throw InputError("--shard auto/N: neither SLURM_ARRAY_TASK_ID nor JOB_COMPLETION_INDEX is set");
    first = env;
  }
  if (slash == std::string::npos || !to_int(first, index) || !to_int(text.substr(slash + 1), count) || count < 1 ||
      index >= count)
    throw InputError("--shard: expected I/N with 0 <= I < N (or auto/N), got '" + text + "' (index '" + first + "')");
}

CampaignSummary merge_campaigns(const std::vector<std::string>& shard_dirs, const std::string& out_dir) {
  if (shard_dirs.empty()) throw InputError("merge: no shard directories given");
  json base;
  std::vector<TrialRecord> all;
  std::vector<std::string> lines;
  std::set<int> shards_seen;
  int shard_count = 0;
  for (const std::string& dir : shard_dirs) {
    std::ifstream mf(dir + "/manifest.json");
    json m = json::parse(mf, nullptr, false);
    if (!mf || m.is_discarded() || !m.contains("shard"))
      throw InputError(dir + "/manifest.json: missing or unreadable (not a campaign directory?)");
    int index = 0, count = 1;
    parse_shard(m["shard"].get<std::string>(), index, count);
    if (!shards_seen.insert(index).second) throw InputError(dir + ": shard " + std::to_string(index) + " given twice");
    m.erase("shard");
    if (base.is_null()) {
      base = m;
      shard_count = count;
    } else if (m != base || count != shard_count) {
      throw InputError(dir + "/manifest.json: not a shard of the same campaign as " + shard_dirs.front());
    }
    std::ifstream in(dir + "/results.jsonl");
    for (std::string l; std::getline(in, l);)
      if (!l.empty()) lines.push_back(l);
    const std::vector<TrialRecord> recs = read_results(dir + "/results.jsonl");
    all.insert(all.end(), recs.begin(), recs.end());
  }
  if (static_cast<int>(shards_seen.size()) != shard_count)
    throw InputError("merge: " + std::to_string(shards_seen.size()) + " of " + std::to_string(shard_count) +
                     " shards given");
  const int throws = base["throws"].get<int>();
  const auto planners = base["planners"].get<std::vector<std::string>>();
  std::map<std::pair<int, std::string>, int> seen;
  for (const TrialRecord& r : all) ++seen[{r.index, r.planner}];
  for (int i = 0; i < throws; ++i)
    for (const std::string& p : planners) {
      const int n = seen[{i, p}];
      if (n != 1)
        throw InputError("merge: trial " + std::to_string(i) + " of planner " + p + " is present " + std::to_string(n) +
                         " times (expected exactly once; resume the shard that holds it)");
    }
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw InputError(out_dir + ": cannot create the output directory: " + ec.message());
  if (fs::exists(fs::path(out_dir) / "results.jsonl")) throw InputError(out_dir + "/results.jsonl exists: merge into a new directory");
  // Sorted by (index, planner), the order an unsharded single-worker run would not guarantee either.
  std::sort(lines.begin(), lines.end(), [](const std::string& a, const std::string& b) {
    const json ja = json::parse(a), jb = json::parse(b);
    return std::make_pair(ja["index"].get<int>(), ja["planner"].get<std::string>()) <
           std::make_pair(jb["index"].get<int>(), jb["planner"].get<std::string>());
  });
  {
    std::ofstream out(fs::path(out_dir) / "results.jsonl");
    for (const std::string& l : lines) out << l << "\n";
    base["shard"] = "0/1";
    std::ofstream(fs::path(out_dir) / "manifest.json") << base.dump(2) << "\n";
    if (!out.flush()) throw InputError(out_dir + "/results.jsonl: write failed");
  }
  const CampaignSummary summary = summarize_results(all, planners);
  write_campaign_summary(summary, out_dir);
  return summary;
}

void write_campaign_summary(const CampaignSummary& s, const std::string& dir) {
  const fs::path d = dir;
  {
    std::ofstream txt(d / "summary.txt");
    print_campaign_summary(s, txt);
  }
  json j;
  j["throws"] = s.throws;
  j["paired"] = {{"both", s.both}, {"only_first", s.only_first}, {"only_second", s.only_second}};
  std::ofstream csv(d / "summary.csv");
  csv << "planner,trials,caught,rate,ci_low,ci_high,plan_ms_mean,plan_ms_p50,plan_ms_p99,cost_mean\n";
  for (const PlannerSummary& p : s.planners) {
    j["planners"].push_back({{"planner", p.planner}, {"trials", p.trials}, {"caught", p.caught}, {"rate", p.rate},
                             {"ci95", {p.ci_low, p.ci_high}}, {"reasons", p.reasons}, {"cost_mean", p.cost_mean},
                             {"plan_ms", {{"mean", p.plan_ms_mean}, {"p50", p.plan_ms_p50}, {"p99", p.plan_ms_p99}}}});
    csv << p.planner << "," << p.trials << "," << p.caught << "," << p.rate << "," << p.ci_low << "," << p.ci_high << ","
        << p.plan_ms_mean << "," << p.plan_ms_p50 << "," << p.plan_ms_p99 << "," << p.cost_mean << "\n";
  }
  std::ofstream(d / "summary.json") << j.dump(2) << "\n";
}

void print_campaign_summary(const CampaignSummary& s, std::ostream& out) {
  char buf[256];
  out << "campaign summary: " << s.throws << " throws\n";
  std::snprintf(buf, sizeof buf, "%-22s %7s %9s %17s %10s %10s %10s %8s  %s\n", "planner", "trials", "caught",
                "95% interval", "plan ms", "p50 ms", "p99 ms", "cost", "failures");
  out << buf;
  for (const PlannerSummary& p : s.planners) {
    std::string reasons;
    for (const auto& [k, v] : p.reasons) reasons += (reasons.empty() ? "" : ", ") + k + " " + std::to_string(v);
    std::snprintf(buf, sizeof buf, "%-22s %7d %8.2f%% %7.2f-%6.2f %% %10.3f %10.3f %10.3f %8.4f  %s\n",
                  p.planner.c_str(), p.trials, 100 * p.rate, 100 * p.ci_low, 100 * p.ci_high, p.plan_ms_mean,
                  p.plan_ms_p50, p.plan_ms_p99, p.cost_mean, reasons.empty() ? "-" : reasons.c_str());
    out << buf;
  }
  if (s.planners.size() >= 2)
    out << "paired on the same throws: both caught " << s.both << ", only " << s.planners[0].planner << " "
        << s.only_first << ", only " << s.planners[1].planner << " " << s.only_second << "\n";
  out << "paper, Table III (real robot, 75 throws each): DS(0.05,0.05,0.05) 76.00 % / 6.08 ms; SQP 69.33 % / 6.57 ms\n";
}

}  // namespace catchsim
