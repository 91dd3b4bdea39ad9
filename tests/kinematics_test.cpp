#include "catchsim/throws/random.hpp"
#include "catchsim/robot/ik.hpp"
#include "catchsim/robot/kinematics.hpp"
#include "catchsim/robot/ur_ik_core.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace catchsim {
namespace {

using testing::robot;

JointVector random_configuration(Rng& rng) {
  JointVector q;
  for (int i = 0; i < kArmDof; ++i) q[i] = rng.uniform(-kPi, kPi);
  q[kBaseX] = rng.uniform(-1.5, 1.5);
  q[kBaseY] = rng.uniform(-1.5, 1.5);
  return q;
}

double angle_distance(double a, double b) { return std::abs(std::remainder(a - b, 2.0 * kPi)); }

TEST(ForwardKinematics, ZeroConfigurationMatchesHandComputedPose) {
  const RobotModel& m = robot();
  // At q = 0 the UR10 lies stretched along DH x0: flange at (a2 + a3, -(d4 + d6), d1 - d5) with
  // z6 = -y0; base_link (the arm frame) is DH frame 0 turned by pi about z.
  const EndEffector ee = forward_kinematics(m, JointVector::Zero());
  const double y = m.dh.d4 + m.dh.d6 + m.tool_offset;
  EXPECT_NEAR(ee.p_WE.x(), -(m.dh.a2 + m.dh.a3) + m.p_BA.x(), 1e-12);
  EXPECT_NEAR(ee.p_WE.y(), y + m.p_BA.y(), 1e-12);
  EXPECT_NEAR(ee.p_WE.z(), m.dh.d1 - m.dh.d5 + m.p_BA.z(), 1e-12);
  EXPECT_NEAR((ee.n_W - Eigen::Vector3d(0, 1, 0)).norm(), 0.0, 1e-12);
}

TEST(ForwardKinematics, BaseTranslatesTheEndEffector) {
  const RobotModel& m = robot();
  JointVector q = m.q_start;
  const EndEffector a = forward_kinematics(m, q);
  q[kBaseX] += 0.3;
  q[kBaseY] -= 0.2;
  const EndEffector b = forward_kinematics(m, q);
  EXPECT_NEAR((b.p_WE - a.p_WE - Eigen::Vector3d(0.3, -0.2, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((b.n_W - a.n_W).norm(), 0.0, 1e-15);
}

TEST(ForwardKinematics, EachModelsArmYawInTurn) {
  // The arm frame's rotation is kept for the last yaw asked: two models asked in turn must each
  // get their own, a quarter turn of the arm mount turning the zero pose's catch point about z.
  RobotModel turned = robot();
  turned.yaw_BA = robot().yaw_BA + 0.5 * kPi;
  const JointVector q = JointVector::Zero();
  for (int round = 0; round < 2; ++round) {
    const Eigen::Vector3d a = forward_kinematics(robot(), q).p_WE - robot().p_BA;
    const Eigen::Vector3d b = forward_kinematics(turned, q).p_WE - turned.p_BA;
    EXPECT_NEAR(b.x(), -a.y(), 1e-12) << "round " << round;
    EXPECT_NEAR(b.y(), a.x(), 1e-12) << "round " << round;
    EXPECT_NEAR(b.z(), a.z(), 1e-12) << "round " << round;
    EXPECT_TRUE(in_catch_space(turned, forward_kinematics(turned, q).p_WE, 0.0, 0.0) ==
                in_catch_space(robot(), forward_kinematics(robot(), q).p_WE, 0.0, 0.0));
    EXPECT_NEAR((catch_point_in_arm(turned, forward_kinematics(turned, q).p_WE, 0.0, 0.0) -
                 catch_point_in_arm(robot(), forward_kinematics(robot(), q).p_WE, 0.0, 0.0))
                    .norm(),
                0.0, 1e-12);
  }
}

TEST(ForwardKinematics, JacobianMatchesFiniteDifferences) {
  const RobotModel& m = robot();
  Rng rng(testing::test_seed(), 0, 1);
  for (int trial = 0; trial < 200; ++trial) {
    const JointVector q = random_configuration(rng);
    EndEffectorJacobian J;
    forward_kinematics(m, q, &J);
    for (int j = 0; j < kDof; ++j) {
      const double h = 1e-6;
      JointVector qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      const EndEffector ep = forward_kinematics(m, qp), em = forward_kinematics(m, qm);
      EXPECT_LT((J.J_p.col(j) - (ep.p_WE - em.p_WE) / (2 * h)).norm(), 1e-7) << "joint " << j;
      EXPECT_LT((J.J_n.col(j) - (ep.n_W - em.n_W) / (2 * h)).norm(), 1e-7) << "joint " << j;
    }
  }
}

TEST(ForwardKinematics, FromSinesAndCosinesAsFromTheAngles) {
  // The angle form computes the sines and cosines and calls the other: bit for bit the same.
  const RobotModel& m = robot();
  Rng rng(testing::test_seed(), 0, 3);
  for (int trial = 0; trial < 200; ++trial) {
    const JointVector q = random_configuration(rng);
    ArmSinCos arm;
    for (int i = 0; i < kArmDof; ++i) {
      arm.sin[i] = std::sin(q[i]);
      arm.cos[i] = std::cos(q[i]);
    }
    EndEffectorJacobian Ja, Jb;
    const EndEffector a = forward_kinematics(m, q, &Ja);
    const EndEffector b = forward_kinematics(m, q[kBaseX], q[kBaseY], arm, &Jb);
    EXPECT_EQ(a.p_WE, b.p_WE) << "trial " << trial;
    EXPECT_EQ(a.n_W, b.n_W) << "trial " << trial;
    EXPECT_EQ(Ja.J_p, Jb.J_p) << "trial " << trial;
    EXPECT_EQ(Ja.J_n, Jb.J_n) << "trial " << trial;
  }
}

/// Records each joint's sine and cosine as the IK offers them to precheck, and checks at every
/// solution that they are the solution's own: matched DS's forward kinematics takes them so (with
/// the angles worked out at the solution, Late).
template <bool Late>
struct SinCosRecorder {
  static constexpr bool kAnglesAtSolution = Late;
  const RobotModel& m;
  double x, y;
  ArmSinCos arm;
  int solutions = 0;
  double worst = 0.0;
  bool precheck(int i, double s, double c) {
    arm.sin[i] = s;
    arm.cos[i] = c;
    return true;
  }
  bool joint(int, double) { return true; }
  void solution(const ArmVector& q_arm) {
    JointVector q;
    q << q_arm, x, y;
    EndEffectorJacobian Ja, Jb;
    const EndEffector a = forward_kinematics(m, q, &Ja);
    const EndEffector b = forward_kinematics(m, x, y, arm, &Jb);
    worst = std::max({worst, (a.p_WE - b.p_WE).norm(), (a.n_W - b.n_W).norm(), (Ja.J_p - Jb.J_p).norm(),
                      (Ja.J_n - Jb.J_n).norm()});
    ++solutions;
  }
};

TEST(ForwardKinematics, FromTheSinesAndCosinesTheIkOffersAsFromItsAngles) {
  const RobotModel& m = robot();
  const detail::UrIkGeometry g = detail::make_ik_geometry(m);
  Rng rng(testing::test_seed(), 0, 4);
  int solutions = 0, late_solutions = 0;
  double worst = 0.0;
  for (int trial = 0; trial < 500; ++trial) {
    const JointVector q = random_configuration(rng);
    const EndEffector ee = forward_kinematics(m, q);
    const Eigen::Isometry3d X_D0W = dh0_in_world(m, q[kBaseX], q[kBaseY]).inverse();
    SinCosRecorder<false> r{m, q[kBaseX], q[kBaseY], {}, 0, 0.0};
    SinCosRecorder<true> late{m, q[kBaseX], q[kBaseY], {}, 0, 0.0};
    r.arm.sin[5] = late.arm.sin[5] = std::sin(q[5]);
    r.arm.cos[5] = late.arm.cos[5] = std::cos(q[5]);
    detail::enumerate_ik(g, X_D0W * ee.p_WE, X_D0W.linear() * ee.n_W, q[5], r);
    detail::enumerate_ik(g, X_D0W * ee.p_WE, X_D0W.linear() * ee.n_W, q[5], late);
    solutions += r.solutions;
    late_solutions += late.solutions;
    worst = std::max({worst, r.worst, late.worst});
  }
  EXPECT_GT(solutions, 500 * 4);
  EXPECT_EQ(late_solutions, solutions);
  EXPECT_LT(worst, 1e-9);  // 1.2e-12 seen near singularities; the other elbow's sine of q3 gives 4.0
}

/// Cuts branches in both ways, by fixed rules, and keeps every solution it is given.
template <bool Late>
struct CuttingRecorder {
  static constexpr bool kAnglesAtSolution = Late;
  std::vector<ArmVector> found;
  int joints = 0;
  bool precheck(int i, double s, double) const { return !(i == 3 && s > 0.9); }
  bool joint(int i, double q) {
    ++joints;
    return !(i == 2 && q > 2.0) && !(i == 0 && q < -2.5) && !(i == 1 && q > 1.0);
  }
  void solution(const ArmVector& q) { found.push_back(q); }
};

TEST(InverseKinematics, AnglesWorkedOutAtTheSolutionGiveTheSameSolutions) {
  // Matched DS asks for the angles only once a branch passed every precheck: the same solutions,
  // bit for bit, in the same order, whatever joint() and precheck cut.
  const RobotModel& m = robot();
  const detail::UrIkGeometry g = detail::make_ik_geometry(m);
  Rng rng(testing::test_seed(), 0, 5);
  std::size_t solutions = 0;
  int eager_joints = 0, late_joints = 0;
  for (int trial = 0; trial < testing::scaled(2000); ++trial) {
    const JointVector q = random_configuration(rng);
    const EndEffector ee = forward_kinematics(m, q);
    const Eigen::Isometry3d X_D0W = dh0_in_world(m, q[kBaseX], q[kBaseY]).inverse();
    CuttingRecorder<false> eager;
    CuttingRecorder<true> late;
    detail::enumerate_ik(g, X_D0W * ee.p_WE, X_D0W.linear() * ee.n_W, q[5], eager);
    detail::enumerate_ik(g, X_D0W * ee.p_WE, X_D0W.linear() * ee.n_W, q[5], late);
    ASSERT_EQ(late.found.size(), eager.found.size()) << "trial " << trial;
    for (std::size_t k = 0; k < eager.found.size(); ++k) EXPECT_EQ(late.found[k], eager.found[k]) << "trial " << trial;
    solutions += eager.found.size();
    eager_joints += eager.joints;
    late_joints += late.joints;
  }
  EXPECT_GT(solutions, static_cast<std::size_t>(testing::scaled(2000)));
  EXPECT_NE(late_joints, eager_joints);  // the two orders did differ
}

// Every branch reproduces the target, and the configuration that made the target is among them.
TEST(InverseKinematics, RoundTripsOverSeededRandomConfigurations) {
  const RobotModel& m = robot();
  const int count = testing::scaled(100000);
  Rng rng(testing::test_seed(), 0, 2);
  int found = 0, checked_membership = 0, branches = 0;
  for (int trial = 0; trial < count; ++trial) {
    const JointVector q = random_configuration(rng);
    const EndEffector ee = forward_kinematics(m, q);
    const IkSolutions sol = solve_ik(m, {ee.p_WE, ee.n_W, q[kBaseX], q[kBaseY]}, q[5]);
    ASSERT_EQ(sol.status, IkStatus::Ok) << "trial " << trial;
    ASSERT_GE(sol.count, 1);
    ASSERT_LE(sol.count, 8);
    bool has_generator = false;
    for (int k = 0; k < sol.count; ++k) {
      JointVector qk = q;
      qk.head<kArmDof>() = sol.q[static_cast<std::size_t>(k)];
      for (int i = 0; i < kArmDof; ++i) {
        ASSERT_GE(qk[i], m.limits(i).q_min);
        ASSERT_LE(qk[i], m.limits(i).q_max);
      }
      const EndEffector ek = forward_kinematics(m, qk);
      ASSERT_LT((ek.p_WE - ee.p_WE).norm(), 1e-9) << "trial " << trial << " branch " << k;
      ASSERT_LT((ek.n_W - ee.n_W).norm(), 1e-9) << "trial " << trial << " branch " << k;
      double worst = 0.0;
      for (int i = 0; i < kArmDof; ++i) worst = std::max(worst, angle_distance(qk[i], q[i]));
      has_generator = has_generator || worst < 1e-6;
      ++branches;
    }
    // Near the wrist singularity q234 is ill-conditioned and the generator is only one of a
    // continuum; everywhere else it must come back.
    if (std::abs(std::sin(q[4])) > 1e-3) {
      ++checked_membership;
      EXPECT_TRUE(has_generator) << "trial " << trial;
      found += has_generator;
    }
  }
  EXPECT_EQ(found, checked_membership);
  EXPECT_GT(checked_membership, count * 99 / 100);
  EXPECT_GT(branches, count * 4);
}

TEST(InverseKinematics, FarTargetIsUnreachable) {
  const RobotModel& m = robot();
  const IkSolutions s = solve_ik(m, {Eigen::Vector3d(5.0, 0.0, 1.0), Eigen::Vector3d(1, 0, 0), 0, 0});
  EXPECT_EQ(s.status, IkStatus::Unreachable);
  EXPECT_EQ(s.count, 0);
}

TEST(InverseKinematics, WristCentreOnTheBaseAxisIsUnreachable) {
  // The shoulder offset d4 makes points on the z0 axis unreachable for the wrist centre.
  const RobotModel& m = robot();
  const Eigen::Vector3d n(0, 0, 1);
  const Eigen::Vector3d p = m.p_BA + Eigen::Vector3d(0, 0, 0.6) + (m.dh.d6 + m.tool_offset) * n;
  EXPECT_EQ(solve_ik(m, {p, n, 0, 0}).status, IkStatus::Unreachable);
}

TEST(InverseKinematics, SingularBranchIsSkippedAndTheRestAreExact) {
  // sin q5 = 0 on one shoulder branch: the tool axis is parallel to joint 2's axis, so q2 + q3 + q4
  // is undetermined there; the other shoulder branch is regular and must still be exact.
  const RobotModel& m = robot();
  JointVector q = JointVector::Zero();
  q[1] = -1.0;
  q[2] = 1.2;
  q[4] = 0.0;
  const EndEffector ee = forward_kinematics(m, q);
  const IkSolutions s = solve_ik(m, {ee.p_WE, ee.n_W, 0, 0});
  ASSERT_EQ(s.status, IkStatus::Ok);
  EXPECT_EQ(s.count, 4);
  for (int k = 0; k < s.count; ++k) {
    JointVector qk = q;
    qk.head<kArmDof>() = s.q[static_cast<std::size_t>(k)];
    const EndEffector ek = forward_kinematics(m, qk);
    EXPECT_LT((ek.p_WE - ee.p_WE).norm(), 1e-9);
    EXPECT_LT((ek.n_W - ee.n_W).norm(), 1e-9);
  }
}

TEST(InverseKinematics, AllBranchesSingularIsReported) {
  // With a vanishing shoulder offset both q1 roots share the joint-2 axis, so a normal along it
  // is singular on every branch.
  RobotModel m = robot();
  m.dh.d4 = 1e-12;
  JointVector q = JointVector::Zero();
  q[1] = -1.0;
  q[2] = 1.2;
  const EndEffector ee = forward_kinematics(m, q);
  const IkSolutions s = solve_ik(m, {ee.p_WE, ee.n_W, 0, 0});
  EXPECT_EQ(s.status, IkStatus::Singular);
  EXPECT_EQ(s.count, 0);
}

TEST(InverseKinematics, NonFiniteInputIsReportedNotPropagated) {
  const RobotModel& m = robot();
  const double nan = std::nan("");
  EXPECT_EQ(solve_ik(m, {Eigen::Vector3d(nan, 0, 1), Eigen::Vector3d(1, 0, 0), 0, 0}).status,
            IkStatus::InvalidInput);
  EXPECT_EQ(solve_ik(m, {Eigen::Vector3d(1, 0, 1), Eigen::Vector3d(0, 0, 0), 0, 0}).status,
            IkStatus::InvalidInput);
  EXPECT_EQ(solve_ik(m, {Eigen::Vector3d(1, 0, 1), Eigen::Vector3d(1, 0, 0), 0, HUGE_VAL}).status,
            IkStatus::InvalidInput);
}

TEST(InverseKinematics, NarrowLimitsGiveOutOfLimits) {
  RobotModel m = robot();
  for (int i = 0; i < kArmDof; ++i) m.joints[static_cast<std::size_t>(i)].limits.q_min = 3.0;
  for (int i = 0; i < kArmDof; ++i) m.joints[static_cast<std::size_t>(i)].limits.q_max = 3.1;
  const EndEffector ee = forward_kinematics(m, robot().q_start);
  EXPECT_EQ(solve_ik(m, {ee.p_WE, ee.n_W, 0, 0}, 3.05).status, IkStatus::OutOfLimits);
}

TEST(WrapIntoLimits, ShiftsByWholeTurns) {
  JointLimits l{-kPi, kPi, 1, 1};
  double q = 3 * kPi / 2;
  EXPECT_TRUE(wrap_into_limits(q, l));
  EXPECT_NEAR(q, -kPi / 2, 1e-12);
  JointLimits wide{0.0, 2 * kPi, 1, 1};
  q = -0.5;
  EXPECT_TRUE(wrap_into_limits(q, wide));
  EXPECT_NEAR(q, 2 * kPi - 0.5, 1e-12);
  JointLimits narrow{0.0, 1.0, 1, 1};
  q = 2.0;
  EXPECT_FALSE(wrap_into_limits(q, narrow));
  EXPECT_EQ(q, 2.0);
}

}  // namespace
}  // namespace catchsim
