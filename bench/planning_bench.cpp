// Google Benchmark figures for the planning core: IK, the ramp, one DS and one SQP plan.
// Run: build/release/bench/catchsim_bench

#include "catchsim/throws/throws.hpp"
#include "catchsim/throws/random.hpp"
#include "catchsim/planners/planner.hpp"
#include "catchsim/robot/ik.hpp"
#include "catchsim/robot/kinematics.hpp"
#include "catchsim/robot/trapezoid.hpp"

#include <benchmark/benchmark.h>

#include <vector>

namespace catchsim {
namespace {

const RobotModel& robot() {
  static const RobotModel m = load_robot_model(std::string(CATCHSIM_ASSETS_DIR) + "/robot/ur10_ridgeback.json");
  return m;
}

const ThrowDistribution& table1() {
  static const ThrowDistribution d =
      load_throw_distribution(std::string(CATCHSIM_ASSETS_DIR) + "/throws/table1.json", robot());
  return d;
}

std::vector<IkTarget> ik_targets() {
  Rng rng(1, 0);
  std::vector<IkTarget> out;
  for (int i = 0; i < 1024; ++i) {
    JointVector q = JointVector::Zero();
    for (int j = 0; j < kArmDof; ++j) q[j] = rng.uniform(-kPi, kPi);
    const EndEffector ee = forward_kinematics(robot(), q);
    out.push_back({ee.p_WE, ee.n_W, 0.0, 0.0});
  }
  return out;
}

void BM_ForwardKinematics(benchmark::State& state) {
  const JointVector q = robot().q_start;
  for (auto _ : state) benchmark::DoNotOptimize(forward_kinematics(robot(), q));
}
BENCHMARK(BM_ForwardKinematics);

void BM_InverseKinematicsAllBranches(benchmark::State& state) {
  const auto targets = ik_targets();
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(solve_ik(robot(), targets[i++ % targets.size()]));
}
BENCHMARK(BM_InverseKinematicsAllBranches);

void BM_RampSolve(benchmark::State& state) {
  const JointLimits& lim = robot().limits(0);
  double qf = 0.1;
  for (auto _ : state) {
    benchmark::DoNotOptimize(plan_ramp(0.0, 0.2, qf, 0.6, lim));
    qf = qf > 0.5 ? 0.1 : qf + 1e-3;
  }
}
BENCHMARK(BM_RampSolve);

std::vector<CatchProblem> table1_problems() {
  std::vector<CatchProblem> out;
  for (int i = 0; i < 256; ++i) {
    const Throw t = resolve_throw(table1(), 1, static_cast<std::uint64_t>(i)).release;
    CatchProblem p;
    p.ball = BallParabola::ballistic(t.p, t.v);
    p.q0 = robot().q_start;
    out.push_back(p);
  }
  return out;
}

void plan_bench(benchmark::State& state, const char* spec) {
  const auto problems = table1_problems();
  auto planner = make_planner(spec, robot());
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(planner->plan(problems[i++ % problems.size()]));
}
BENCHMARK_CAPTURE(plan_bench, DS_0_05, "ds(0.05,0.05,0.05)")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(plan_bench, DS_0_10, "ds(0.10,0.10,0.05)")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(plan_bench, DS_fine_t, "ds(0.05,0.05,0.01)")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(plan_bench, DS_auto_range, "ds:range=auto")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(plan_bench, DS_refine_t, "ds:refine_t=4")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(plan_bench, DS_solve_t, "ds:solve_t=8")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(plan_bench, SQP, "sqp")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(plan_bench, DS_SQP, "ds+sqp")->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace catchsim

BENCHMARK_MAIN();
