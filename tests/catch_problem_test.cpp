#include "catchsim/planners/catch_problem.hpp"
#include "catchsim/robot/kinematics.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace catchsim {
namespace {

using testing::robot;

TEST(Ball, BallisticPrediction) {
  const BallParabola b = BallParabola::ballistic({1, 2, 3}, {4, 5, 6});
  const Eigen::Vector3d p = b.position(0.5), v = b.velocity(0.5);
  EXPECT_NEAR((p - Eigen::Vector3d(3, 4.5, 3 + 3 - 0.5 * kGravity * 0.25)).norm(), 0, 1e-15);
  EXPECT_NEAR((v - Eigen::Vector3d(4, 5, 6 - kGravity * 0.5)).norm(), 0, 1e-15);
}

TEST(Ball, TimeToFloorSolvesEqn10) {
  EXPECT_NEAR(BallParabola::ballistic({0, 0, 1}, {0, 0, 0}).time_to_height(0.0),
              std::sqrt(2.0 / kGravity), 1e-15);
  // Thrown up at 5 m/s from 1 m: 1 + 5t - g/2 t^2 = 0.
  const double g = kGravity;
  EXPECT_NEAR(BallParabola::ballistic({0, 0, 1}, {0, 0, 5}).time_to_height(0.0),
              (5 + std::sqrt(25 + 2 * g)) / g, 1e-12);
  EXPECT_TRUE(std::isinf(BallParabola::ballistic({0, 0, -1}, {0, 0, 0}).time_to_height(0.0)));
}

TEST(CatchProblem, CostIsEqn9) {
  CatchProblem p;
  JointVector qf = JointVector::Zero();
  qf[0] = 1.0;
  qf[3] = -0.5;
  qf[kBaseX] = 0.1;
  qf[kBaseY] = 0.2;
  // w1 (1 + 0.25) + w2 (0.01 + 0.04) with w1 = 1, w2 = 5.
  EXPECT_NEAR(catch_cost(p, qf), 1.25 + 0.25, 1e-15);
  p.weights = {2.0, 10.0};
  EXPECT_NEAR(catch_cost(p, qf), 2.5 + 0.5, 1e-15);
}

TEST(CatchProblem, HorizonIsTheFloorOrTheCap) {
  CatchProblem p;
  p.ball = BallParabola::ballistic({0, 0, 1}, {1, 0, 0});
  EXPECT_NEAR(catch_horizon(p, 10.0), std::sqrt(2.0 / kGravity), 1e-15);
  EXPECT_EQ(catch_horizon(p, 0.2), 0.2);
}

TEST(CatchSpace, SemiCylinderOfEqn7) {
  const RobotModel& m = robot();
  const double xb = 1.0, yb = 2.0;
  const Eigen::Vector3d o = arm_in_world(m, xb, yb).translation();
  EXPECT_TRUE(in_catch_space(m, o + Eigen::Vector3d(1.0, 0.5, 0.5), xb, yb));
  EXPECT_FALSE(in_catch_space(m, o + Eigen::Vector3d(1.3, 0.5, 0.5), xb, yb));  // r = 1.39 > 1.36
  EXPECT_FALSE(in_catch_space(m, o + Eigen::Vector3d(0.5, 0.0, -0.01), xb, yb));
  EXPECT_FALSE(in_catch_space(m, o + Eigen::Vector3d(0.5, 0.0, 2.01), xb, yb));
  EXPECT_TRUE(in_catch_space(m, o + Eigen::Vector3d(0.0, -1.36, 2.0), xb, yb));
}

TEST(Feasibility, HandComputedCases) {
  const RobotModel& m = robot();
  CatchProblem p;
  p.q0 = m.q_start;
  EXPECT_TRUE(check_feasibility(m, p, m.q_start, 0.5).ok());

  // Joint 1 from rest: a = 458 deg/s^2, cruise capped at 86 deg/s; in 0.5 s it covers at most
  // 1.501 * 0.5 - 1.501^2 / (2 * 7.994) = 0.610 rad.
  JointVector q = m.q_start;
  q[0] += 0.60;
  EXPECT_TRUE(check_feasibility(m, p, q, 0.5).ok());
  q[0] = m.q_start[0] + 0.62;
  Feasibility f = check_feasibility(m, p, q, 0.5);
  EXPECT_EQ(f.violation, Violation::Ramp);
  EXPECT_EQ(f.joint, 0);

  q = m.q_start;
  q[kBaseY] = 2.01;
  f = check_feasibility(m, p, q, 0.5);
  EXPECT_EQ(f.violation, Violation::PositionLimit);
  EXPECT_EQ(f.joint, kBaseY);

  EXPECT_EQ(check_feasibility(m, p, m.q_start, 0.0).violation, Violation::Time);

  // Shoulder lift far down puts the catch point below the arm mount: outside Eqn 7.
  JointVector low = JointVector::Zero();
  low[1] = 0.8;
  CatchProblem p_low;
  p_low.q0 = low;
  ASSERT_LT(catch_point_in_arm(m, forward_kinematics(m, low).p_WE, 0, 0).z(), 0.0);
  EXPECT_EQ(check_feasibility(m, p_low, low, 0.5).violation, Violation::CatchSpace);
}

TEST(VerifyCatch, AcceptsAnExactCatchAndRejectsAMiss) {
  const RobotModel& m = robot();
  const EndEffector ee = forward_kinematics(m, m.q_start);
  CatchProblem p;
  p.q0 = m.q_start;
  // A ball that passes through the start catch point at t = 0.4 moving against the normal.
  const double t = 0.4;
  const Eigen::Vector3d v_t = -4.0 * ee.n_W;
  const Eigen::Vector3d v0 = v_t + Eigen::Vector3d(0, 0, kGravity * t);
  const Eigen::Vector3d p0 = ee.p_WE - v0 * t + Eigen::Vector3d(0, 0, 0.5 * kGravity * t * t);
  p.ball = BallParabola::ballistic(p0, v0);
  EXPECT_TRUE(verify_catch(m, p, m.q_start, t).ok);
  JointVector q = m.q_start;
  q[kBaseX] += 0.002;
  const CatchVerification miss = verify_catch(m, p, q, t);
  EXPECT_FALSE(miss.ok);
  EXPECT_NEAR(miss.position_error, 0.002, 1e-9);
  EXPECT_NE(miss.failure.find("misses the ball"), std::string::npos);
}

TEST(CatchProblem, NonFiniteInputNamesTheValue) {
  CatchProblem p;
  p.ball.a1.y() = std::nan("");
  try {
    validate_problem(p);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("ball.a1[1]"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("nan"), std::string::npos) << e.what();
  }
  CatchProblem q;
  q.qd0[3] = HUGE_VAL;
  EXPECT_THROW(validate_problem(q), InputError);
}

}  // namespace
}  // namespace catchsim
