#pragma once
// Shared helpers for the catchsim tests: the robot model and URDF, seeded counts from the environment.

#include "catchsim/sim/robot_description.hpp"
#include "catchsim/sim/trial.hpp"
#include "catchsim/throws/throws.hpp"
#include "catchsim/planners/catch_problem.hpp"
#include "catchsim/robot/robot_model.hpp"

#include <cstdint>
#include <cstdlib>
#include <string>

namespace catchsim::testing {

/// One RK4 step of p' = v, v' = accel(v), for flights whose acceleration depends on the velocity
/// alone (gravity, drag, the Magnus force of a constant spin): the reference the simulator's
/// flights are held to.
template <class Accel>
void rk4_step(Eigen::Vector3d& p, Eigen::Vector3d& v, double h, const Accel& accel) {
  const Eigen::Vector3d a1 = accel(v), v1 = v;
  const Eigen::Vector3d a2 = accel(Eigen::Vector3d(v + 0.5 * h * a1)), v2 = v + 0.5 * h * a1;
  const Eigen::Vector3d a3 = accel(Eigen::Vector3d(v + 0.5 * h * a2)), v3 = v + 0.5 * h * a2;
  const Eigen::Vector3d a4 = accel(Eigen::Vector3d(v + h * a3)), v4 = v + h * a3;
  p += h / 6.0 * (v1 + 2.0 * v2 + 2.0 * v3 + v4);
  v += h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
}

inline std::string asset(const std::string& relative) {
  return std::string(CATCHSIM_ASSETS_DIR) + "/" + relative;
}

inline const RobotModel& robot() {
  static const RobotModel model = load_robot_model(asset("robot/ur10_ridgeback.json"));
  return model;
}

/// The shipped URDF with its meshes, loaded once.
inline const RobotDescription& robot_description() {
  static const RobotDescription d = load_robot_description(asset("robot/ur10_ridgeback.urdf"));
  return d;
}

/// A shipped ball and cup (assets/balls/, assets/cups/) in `c`, with their pairs from the shipped
/// pair table, as a scenario resolves them.
inline void use_ball_and_cup(TrialConfig& c, const std::string& ball = "tennis", const std::string& cup = "lined_cup") {
  c.world.ball = load_ball_params(asset("balls/" + ball + ".json"));
  c.cup = load_cup(asset("cups/" + cup + ".json"));
  resolve_surfaces(load_pair_table(asset("contact/pairs.json")), c.world, c.cup);
}

/// The shipped URDF with the configuration's cup on its flange, as a trial builds it.
inline RobotDescription robot_with_cup(const TrialConfig& c) {
  return with_cup(robot_description(), c.cup, c.world.cup_link);
}

/// The paper's Table I benchmark throws, assets/throws/table1.json.
inline const ThrowDistribution& table1() {
  static const ThrowDistribution d = load_throw_distribution(asset("throws/table1.json"), robot());
  return d;
}

/// The ball state at the planning instant of Table I throw `index`.
inline Throw table1_throw(std::uint64_t seed, std::uint64_t index) {
  return resolve_throw(table1(), seed, index).release;
}

/// issue 16's harder planning set, assets/throws/hard_planning.json.
inline const ThrowDistribution& hard_planning() {
  static const ThrowDistribution d = load_throw_distribution(asset("throws/hard_planning.json"), robot());
  return d;
}

/// A ball state as a drag-free planning problem from the robot's start state.
inline CatchProblem start_problem(const Throw& t) {
  CatchProblem p;
  p.ball = BallParabola::ballistic(t.p, t.v);
  p.q0 = robot().q_start;
  return p;
}

/// Throw `index` of the benchmark's own hard_planning set (seed 1), so that counts over its first
/// throws are the README's rows.
inline CatchProblem hard_planning_problem(std::uint64_t index) {
  return start_problem(resolve_throw(hard_planning(), 1, index).release);
}

/// Seeded sweeps take their seed and count from the environment, so a failure can be rerun or a
/// sweep made longer: CATCHSIM_TEST_SEED, CATCHSIM_TEST_SCALE (multiplies every count).
inline std::uint64_t test_seed() {
  const char* s = std::getenv("CATCHSIM_TEST_SEED");
  return s != nullptr ? std::strtoull(s, nullptr, 10) : 20261213u;
}

inline int scaled(int count) {
  const char* s = std::getenv("CATCHSIM_TEST_SCALE");
  const double k = s != nullptr ? std::strtod(s, nullptr) : 1.0;
  return static_cast<int>(count * (k > 0.0 ? k : 1.0));
}

}  // namespace catchsim::testing
