// Links catchsim::throws and nothing above it: bench-planners (Table I) runs without Bullet, urdfdom
// or assimp. needed_libs.sh then checks the binary's dynamic dependencies.
#include "catchsim/throws/bench_planners.hpp"

#include <cstdio>
#include <iostream>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s ASSETS_DIR\n", argv[0]);
    return 2;
  }
  const std::string assets = argv[1];
  const catchsim::RobotModel model = catchsim::load_robot_model(assets + "/robot/ur10_ridgeback.json");
  catchsim::BenchConfig c;
  c.throws = 20;
  c.planners = {"ds", "sqp"};
  c.distribution = catchsim::load_throw_distribution(assets + "/throws/table1.json", model);
  const catchsim::BenchReport report = catchsim::run_bench_planners(model, c, nullptr);
  catchsim::print_bench_table(report, std::cout);
  return report.rows.size() == 2 && report.rows[0].throws == 20 && report.rows[0].successes > 0 ? 0 : 1;
}
