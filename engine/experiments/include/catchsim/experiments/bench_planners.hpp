#pragma once
/// `catchsim bench-planners`: the paper's Table I, our planners side by side on the same throws.

#include "catchsim/experiments/throws.hpp"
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
  std::vector<char> success;  ///< per throw, for paired comparisons
};

struct BenchConfig {
  int throws = 9000;
  std::uint64_t seed = 1;
  std::string throws_file;        ///< when set, replaces the generated throws (throws_csv.hpp)
  /// The throws' distribution (assets/throws/table1.json in the CLI); a thrower's release state
  /// is the planning instant.
  ThrowDistribution distribution;
  double threshold_ms = 50.0;     ///< computation threshold for a success
  std::vector<std::string> planners = {"ds(0.05,0.05,0.05)", "ds(0.10,0.10,0.05)",
                                       "ds(0.05,0.05,0.01)", "sqp"};
};

struct BenchReport {
  BenchConfig config;
  int throws = 0;
  std::vector<BenchRow> rows;
};

/// Runs every planner over the same throws, single-threaded, from the robot's start state.
/// Progress lines go to `progress` (may be null).
BenchReport run_bench_planners(const RobotModel& model, const BenchConfig& config,
                               std::ostream* progress);

void print_bench_table(const BenchReport& report, std::ostream& out);
void write_bench_json(const BenchReport& report, const std::string& path);

}  // namespace catchsim
