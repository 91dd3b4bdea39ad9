#include "catchsim/throws/bench_planners.hpp"

#include "catchsim/throws/limits.hpp"

#include "catchsim/throws/random.hpp"
#include "catchsim/throws/stats.hpp"
#include "catchsim/throws/throws_csv.hpp"
#include "catchsim/planners/planner.hpp"
#include "catchsim/robot/kinematics.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ostream>
#include <sstream>

namespace catchsim {
namespace {

struct PaperRow {
  const char* planner;
  const char* text;
};
// Table I of the paper (i7-8850H); SQP's row is not in our copy, only the text's description.
constexpr PaperRow kPaper[] = {
    {"DS(0.05,0.05,0.05)", "99.49 %    7.0 ms  1.0931"},
    {"DS(0.10,0.10,0.05)", "99.33 %    2.2 ms  1.1080"},
    {"DS(0.05,0.05,0.01)", "99.60 %   38.5 ms  1.0608"},
    {"SQP", "slightly below DS, ~DS(0.10,0.10,0.05) time, slightly cheaper"},
};

const char* paper_text(const std::string& planner) {
  for (const PaperRow& r : kPaper)
    if (planner == r.planner) return r.text;
  return "-";
}

}  // namespace

BenchReport run_bench_planners(const RobotModel& model, const BenchConfig& config,
                               std::ostream* progress) {
  if (config.throws_file.empty() && config.throws < 1)
    throw InputError("bench-planners: --throws must be >= 1, got " + std::to_string(config.throws));
  if (!std::isfinite(config.threshold_ms) || !(config.threshold_ms > 0.0))
    throw InputError("bench-planners: --threshold-ms must be > 0, got " + format_value(config.threshold_ms));
  if (config.planners.empty() || config.planners.size() > kMaxPlanners)
    throw InputError("bench-planners: --planner: " + std::to_string(config.planners.size()) +
                     " planners given, expected 1 to " + std::to_string(kMaxPlanners));
  // Each throw keeps its state, and per planner its time, cost and success, for the percentiles
  // and the paired table.
  const std::uint64_t per_throw = sizeof(Throw) + config.planners.size() * (2 * sizeof(double) + sizeof(char));
  const std::uint64_t most = kMemoryBudgetBytes / per_throw;
  if (config.throws_file.empty() && static_cast<std::uint64_t>(config.throws) > most)
    throw InputError("bench-planners: --throws: " + std::to_string(config.throws) + " throws x " +
                     std::to_string(config.planners.size()) + " planners would keep " +
                     std::to_string((per_throw * static_cast<std::uint64_t>(config.throws) + (1ull << 29)) >> 30) +
                     " GiB of per-throw results, above the " + std::to_string(kMemoryBudgetBytes >> 30) +
                     " GiB budget: at most " + std::to_string(most) + " throws with these planners");
  std::vector<Throw> throws;
  if (!config.throws_file.empty()) {
    for (const ResolvedThrow& t : read_throws_csv(config.throws_file, forward_kinematics(model, model.q_start).p_WE))
      throws.push_back(t.release);
  } else {
    for (int i = 0; i < config.throws; ++i)
      throws.push_back(resolve_throw(config.distribution, config.seed, static_cast<std::uint64_t>(i)).release);
  }
  std::vector<std::unique_ptr<Planner>> planners;
  for (const std::string& spec : config.planners) {
    try {
      planners.push_back(make_planner(spec, model));
    } catch (const InputError& e) {
      throw InputError("--planner " + spec + ": " + e.what());
    }
  }

  BenchReport report;
  report.config = config;
  report.throws = static_cast<int>(throws.size());
  for (auto& planner : planners) {
    BenchRow row;
    row.planner = planner->name();
    row.throws = report.throws;
    std::vector<double> times;
    double cost_sum = 0.0;
    for (const Throw& t : throws) {
      CatchProblem problem;
      problem.ball = BallParabola::ballistic(t.p, t.v);
      problem.q0 = model.q_start;
      const PlanResult r = planner->plan(problem);
      times.push_back(r.stats.compute_ms);
      row.mean_evaluations += r.stats.evaluations;
      // Success is judged here, not by the planner: FK against the ball, plan_ramp, every limit.
      const bool ok = r.status == PlanStatus::Success && r.stats.compute_ms <= config.threshold_ms &&
                      verify_catch(model, problem, r.q_f, r.t_f).ok;
      row.success.push_back(ok ? 1 : 0);
      row.cost.push_back(ok ? r.cost : 0.0);
      if (ok) {
        ++row.successes;
        cost_sum += r.cost;
      }
    }
    row.success_rate = static_cast<double>(row.successes) / static_cast<double>(row.throws);
    row.mean_ms = mean(times);
    row.median_ms = percentile(times, 0.5);
    row.p99_ms = percentile(times, 0.99);
    row.mean_cost = row.successes > 0 ? cost_sum / row.successes : 0.0;
    if (row.throws > 0) row.mean_evaluations /= row.throws;
    if (progress != nullptr)
      *progress << "bench-planners: " << row.planner << " done (" << row.successes << "/"
                << row.throws << ")\n" << std::flush;
    report.rows.push_back(std::move(row));
  }
  return report;
}

BenchPair pair_rows(const BenchRow& a, const BenchRow& b) {
  BenchPair p;
  p.a = a.planner;
  p.b = b.planner;
  const std::size_t n = std::min(a.success.size(), b.success.size());
  for (std::size_t i = 0; i < n; ++i) {
    p.only_a += a.success[i] && !b.success[i];
    p.only_b += !a.success[i] && b.success[i];
    if (a.success[i] && b.success[i]) {
      ++p.both;
      p.cost_a += a.cost[i];
      p.cost_b += b.cost[i];
      const double margin = 1e-6 * std::max(a.cost[i], b.cost[i]);
      p.cheaper_a += a.cost[i] < b.cost[i] - margin;
      p.cheaper_b += b.cost[i] < a.cost[i] - margin;
    }
  }
  if (p.both > 0) {
    p.cost_a /= p.both;
    p.cost_b /= p.both;
  }
  if (n > 0) p.union_rate = static_cast<double>(p.only_a + p.only_b + p.both) / static_cast<double>(n);
  return p;
}

void print_bench_table(const BenchReport& report, std::ostream& out) {
  const BenchConfig& c = report.config;
  char buf[256];
  out << "bench-planners: " << report.throws << (report.throws == 1 ? " throw, " : " throws, ")
      << (c.throws_file.empty() ? "seed " + std::to_string(c.seed) : "from " + c.throws_file)
      << ", robot at its start state, one thread, threshold " << format_value(c.threshold_ms)
      << " ms\n";
  if (c.throws_file.empty()) out << "throws: " << c.distribution.name << ", " << describe(c.distribution) << "\n";
  int width = 20;
  for (const BenchRow& r : report.rows) width = std::max(width, static_cast<int>(r.planner.size()));
  std::snprintf(buf, sizeof buf, "%-*s %9s %9s %9s %9s %9s   %s\n", width, "planner", "success", "mean ms",
                "median ms", "p99 ms", "mean cost", "paper (Table I): success, time, cost");
  out << buf;
  for (const BenchRow& r : report.rows) {
    std::snprintf(buf, sizeof buf, "%-*s %8.2f%% %9.3f %9.3f %9.3f %9.4f   %s\n", width, r.planner.c_str(),
                  100.0 * r.success_rate, r.mean_ms, r.median_ms, r.p99_ms, r.mean_cost,
                  paper_text(r.planner));
    out << buf;
  }
  // Velocity matching's plan-time target is set against the paper's DS(0.05) (Table I's first row):
  // printed when both ran.
  const BenchRow* ds = nullptr;
  for (const BenchRow& r : report.rows)
    if (r.planner == kPaper[0].planner) ds = &r;
  if (ds != nullptr && ds->median_ms > 0.0)
    for (const BenchRow& r : report.rows)
      if (r.planner.find("match=") != std::string::npos) {
        std::snprintf(buf, sizeof buf, "median plan against %s's: %-*s %6.2fx (matching's target: at most 2x)\n",
                      ds->planner.c_str(), width, r.planner.c_str(), r.median_ms / ds->median_ms);
        out << buf;
      }
  // Every row paired with SQP on the same throws (the JSON has every pair).
  const BenchRow* sqp = nullptr;
  for (const BenchRow& r : report.rows)
    if (r.planner == "SQP") sqp = &r;
  if (sqp == nullptr) return;
  for (const BenchRow& r : report.rows) {
    if (&r == sqp) continue;
    const BenchPair p = pair_rows(r, *sqp);
    std::snprintf(buf, sizeof buf,
                  "paired with SQP: %-*s caught %4d it missed, it caught %4d; either %6.2f%%; "
                  "cost where both caught (%d) %.4f vs %.4f\n",
                  width, r.planner.c_str(), p.only_a, p.only_b, 100.0 * p.union_rate, p.both, p.cost_a, p.cost_b);
    out << buf;
  }
}

void write_bench_json(const BenchReport& report, const std::string& path) {
  nlohmann::json j;
  j["throws"] = report.throws;
  j["seed"] = report.config.seed;
  if (!report.config.throws_file.empty()) j["throws_file"] = report.config.throws_file;
  j["threshold_ms"] = report.config.threshold_ms;
  j["rows"] = nlohmann::json::array();
  for (const BenchRow& r : report.rows)
    j["rows"].push_back({{"planner", r.planner},
                         {"success_rate", r.success_rate},
                         {"successes", r.successes},
                         {"mean_ms", r.mean_ms},
                         {"median_ms", r.median_ms},
                         {"p99_ms", r.p99_ms},
                         {"mean_cost", r.mean_cost},
                         {"mean_evaluations", r.mean_evaluations}});
  j["paired"] = nlohmann::json::array();
  for (std::size_t a = 0; a < report.rows.size(); ++a)
    for (std::size_t b = a + 1; b < report.rows.size(); ++b) {
      const BenchPair p = pair_rows(report.rows[a], report.rows[b]);
      j["paired"].push_back({{"a", p.a},
                             {"b", p.b},
                             {"only_a", p.only_a},
                             {"only_b", p.only_b},
                             {"both", p.both},
                             {"union_rate", p.union_rate},
                             {"mean_cost_a_both", p.cost_a},
                             {"mean_cost_b_both", p.cost_b},
                             {"cheaper_a", p.cheaper_a},
                             {"cheaper_b", p.cheaper_b}});
    }
  fields::write_file(path, j.dump(2) + "\n");
}

}  // namespace catchsim
