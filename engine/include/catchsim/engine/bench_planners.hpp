#pragma once
/// `catchsim bench-planners`: the paper's Table I, our planners side by side on the same throws.

#include "catchsim/robot/robot_model.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

namespace catchsim {

/// A ball state at t = 0 (the planning instant), in the world.
struct BallThrow {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
};

/// How the Table I throws are drawn (the paper gives only "reach a sphere centred on the end
/// effector after 0.7 s, reachable within 0.7 s"; these are our choices, printed with the table).
struct Table1ThrowParams {
  double arrival_time = 0.7;       ///< s after t = 0
  double sphere_radius = 0.5;      ///< arrival point uniform in this ball around the start catch point, m
  double height_min = 1.0;         ///< ball height at t = 0, m (a throw at about shoulder height)
  double height_max = 2.0;
  double speed_min = 3.5;          ///< horizontal ball speed, m/s
  double speed_max = 6.0;
  double azimuth_spread_deg = 90;  ///< the ball comes from the start normal's azimuth +- this
};

/// Throw i of seed s depends on (s, i) alone.
BallThrow table1_throw(const RobotModel& model, const Table1ThrowParams& params, std::uint64_t seed,
                       std::uint64_t index);

/// Reads a CSV with header px,py,pz,vx,vy,vz. Throws InputError listing bad lines by number.
std::vector<BallThrow> read_throws_csv(const std::string& path);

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
  std::string throws_file;        ///< when set, replaces the generated throws
  double threshold_ms = 50.0;     ///< computation threshold for a success
  std::vector<std::string> planners = {"ds(0.05,0.05,0.05)", "ds(0.10,0.10,0.05)",
                                       "ds(0.05,0.05,0.01)", "sqp"};
  Table1ThrowParams throw_params;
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
