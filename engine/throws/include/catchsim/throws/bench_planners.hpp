#pragma once
/// `catchsim bench-planners`: the paper's Table I, our planners side by side on the same throws.

#include "catchsim/throws/throws.hpp"
#include "catchsim/robot/robot_model.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

namespace catchsim {

struct BenchRow {
  std::string planner;
  int throws = 0;
  int successes = 0;
  double success_rate = 0.0;
  double mean_ms = 0.0;
  double median_ms = 0.0;
  double p99_ms = 0.0;
  double mean_cost = 0.0;  ///< over successful throws
  double mean_evaluations = 0.0;  ///< SLSQP objective evaluations per plan (0 for DS)
  std::vector<char> success;  ///< per throw, for paired comparisons
  std::vector<double> cost;   ///< per throw, its plan's cost where it succeeded
};

/// Two rows on the same throws: what each catches that the other misses, and their costs where
/// both catch.
struct BenchPair {
  std::string a, b;
  int only_a = 0, only_b = 0, both = 0;
  double union_rate = 0.0;       ///< caught by either
  double cost_a = 0.0, cost_b = 0.0;  ///< mean cost over the throws both catch
  int cheaper_a = 0, cheaper_b = 0;   ///< of those, where one is cheaper by more than 1e-6 relative
};

struct BenchConfig {
  int throws = 9000;
  std::uint64_t seed = 1;
  std::string throws_file;        ///< when set, replaces the generated throws (throws_csv.hpp)
  /// The throws' distribution (assets/throws/table1.json in the CLI); a thrower's release state
  /// is the planning instant.
  ThrowDistribution distribution;
  double threshold_ms = 50.0;     ///< computation threshold for a success
  std::vector<std::string> planners = {"ds(0.05,0.05,0.05)", "ds(0.10,0.10,0.05)", "ds(0.05,0.05,0.01)",
                                       "ds:range=auto",      "ds:refine_t=4",      "ds:solve_t=8",
                                       "sqp",                "ds+sqp"};
};

struct BenchReport {
  BenchConfig config;
  int throws = 0;
  std::vector<BenchRow> rows;
};

/// Row a against row b of the same report.
BenchPair pair_rows(const BenchRow& a, const BenchRow& b);

/// Runs every planner over the same throws, single-threaded, from the robot's start state.
/// Progress lines go to `progress` (may be null).
BenchReport run_bench_planners(const RobotModel& model, const BenchConfig& config,
                               std::ostream* progress);

void print_bench_table(const BenchReport& report, std::ostream& out);
void write_bench_json(const BenchReport& report, const std::string& path);

}  // namespace catchsim
