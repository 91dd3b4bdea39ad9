#include "catchsim/throws/random.hpp"
#include "catchsim/robot/trapezoid.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace catchsim {
namespace {

const JointLimits kArm{-kPi, kPi, 86.0 * kPi / 180.0, 458.0 * kPi / 180.0};

TEST(Ramp, ReachesTargetExactlyWithinLimits) {
  Rng rng(testing::test_seed(), 0, 3);
  const int count = testing::scaled(20000);
  int ok = 0;
  for (int i = 0; i < count; ++i) {
    const JointLimits lim{-10, 10, rng.uniform(0.2, 2.0), rng.uniform(0.5, 10.0)};
    const double q0 = rng.uniform(-1, 1), v0 = rng.uniform(-lim.qd_max, lim.qd_max);
    const double tf = rng.uniform(0.02, 1.5);
    const ReachInterval reach = reach_interval(q0, v0, tf, lim);
    ASSERT_LE(reach.lo, reach.hi);
    const double qf = rng.uniform(reach.lo, reach.hi);
    const RampResult r = plan_ramp(q0, v0, qf, tf, lim);
    ASSERT_EQ(r.status, RampStatus::Ok) << "q0=" << q0 << " v0=" << v0 << " qf=" << qf << " tf=" << tf;
    const Ramp& p = r.ramp;
    EXPECT_NEAR(p.position(tf), qf, 1e-12);
    EXPECT_EQ(p.position(0.0), q0);
    EXPECT_EQ(p.velocity(0.0), v0);
    EXPECT_GE(p.t_accel, 0.0);
    EXPECT_LE(p.t_accel, tf);
    EXPECT_LE(std::abs(p.v_cruise), lim.qd_max * (1 + 1e-12));
    // Acceleration never above the limit, velocity continuous at the phase change.
    for (int k = 0; k <= 100; ++k) EXPECT_LE(std::abs(p.acceleration(tf * k / 100.0)), lim.qdd_max);
    const double eps = 1e-9;
    EXPECT_NEAR(p.velocity(p.t_accel - eps), p.velocity(p.t_accel + eps), 2 * eps * lim.qdd_max + 1e-9);
    // Position is the integral of velocity: midpoint rule over a fine grid.
    double integral = q0;
    const int steps = 2000;
    for (int k = 0; k < steps; ++k) integral += p.velocity((k + 0.5) * tf / steps) * tf / steps;
    EXPECT_NEAR(integral, qf, 1e-3 * lim.qd_max * tf + 1e-6);
    ++ok;
  }
  EXPECT_EQ(ok, count);
}

TEST(Ramp, ReachIntervalIsExactlyWhatPlanRampAccepts) {
  Rng rng(testing::test_seed(), 0, 4);
  for (int i = 0; i < testing::scaled(5000); ++i) {
    const double q0 = rng.uniform(-1, 1), v0 = rng.uniform(-1.5, 1.5), tf = rng.uniform(0.05, 1.0);
    const ReachInterval reach = reach_interval(q0, v0, tf, kArm);
    for (double qf : {reach.lo, reach.hi})
      EXPECT_EQ(plan_ramp(q0, v0, qf, tf, kArm).status, RampStatus::Ok);
    const double out = 1e-6 * (1.0 + std::abs(reach.hi - reach.lo));
    EXPECT_NE(plan_ramp(q0, v0, reach.hi + out, tf, kArm).status, RampStatus::Ok);
    EXPECT_NE(plan_ramp(q0, v0, reach.lo - out, tf, kArm).status, RampStatus::Ok);
  }
}

TEST(Ramp, AcceptsReachEndPointsWhereTheRootIsIllConditioned) {
  // Found in review: near t_a = t_f the root's velocity error is ~1e-8 and a velocity test
  // rejected these end points.
  const double q0 = 2.9245020105115587, v0 = 0.70219325999090754;
  const ReachInterval r = reach_interval(q0, v0, 0.1, kArm);
  const RampResult hi = plan_ramp(q0, v0, r.hi, 0.1, kArm);
  ASSERT_EQ(hi.status, RampStatus::Ok);
  EXPECT_LE(std::abs(hi.ramp.v_cruise), kArm.qd_max);
  const JointLimits base{-2, 2, 0.9, 1.5};
  const double b0 = -0.83791011909189594, bv = 0.25062983501325231, t = 4.3185e-4;
  const ReachInterval rb = reach_interval(b0, bv, t, base);
  EXPECT_EQ(plan_ramp(b0, bv, rb.lo, t, base).status, RampStatus::Ok);
  EXPECT_EQ(plan_ramp(b0, bv, rb.hi, t, base).status, RampStatus::Ok);
}

TEST(Ramp, InfeasibleCasesAreReported) {
  const JointLimits lim{-10, 10, 10.0, 1.0};
  // From rest with a = 1 the farthest point at t = 1 is 0.5: a real root does not exist beyond.
  EXPECT_EQ(plan_ramp(0, 0, 0.6, 1.0, lim).status, RampStatus::NoRealSolution);
  EXPECT_EQ(plan_ramp(0, 0, 0.5, 1.0, lim).status, RampStatus::Ok);
  // A slow joint: reachable in time only with a cruise above qd_max.
  const JointLimits slow{-10, 10, 0.3, 1.0};
  EXPECT_EQ(plan_ramp(0, 0, 0.4, 1.0, slow).status, RampStatus::CruiseTooFast);
  EXPECT_EQ(plan_ramp(0, 0, 0.25, 1.0, slow).status, RampStatus::Ok);
  EXPECT_EQ(plan_ramp(0, 0, 0.1, 0.0, lim).status, RampStatus::InvalidInput);
  EXPECT_EQ(plan_ramp(0, 0, 0.1, -1.0, lim).status, RampStatus::InvalidInput);
  EXPECT_EQ(plan_ramp(std::nan(""), 0, 0.1, 1.0, lim).status, RampStatus::InvalidInput);
  // A joint moving at +1 cannot be back at 0 after 0.5 s with a = 1.
  EXPECT_EQ(plan_ramp(0, 1.0, -0.1, 0.5, lim).status, RampStatus::NoRealSolution);
}

TEST(Ramp, HandComputedDeceleration) {
  // v0 = 1, a = 2, t_f = 1, target 0.75: excess -0.25 -> dv = 2 - sqrt(4 - 1) -> v_f = sqrt(3) - 1.
  const JointLimits lim{-10, 10, 5.0, 2.0};
  const RampResult r = plan_ramp(0.0, 1.0, 0.75, 1.0, lim);
  ASSERT_EQ(r.status, RampStatus::Ok);
  EXPECT_NEAR(r.ramp.v_cruise, std::sqrt(3.0) - 1.0, 1e-12);
  EXPECT_EQ(r.ramp.accel, -2.0);
  EXPECT_NEAR(r.ramp.t_accel, (2.0 - std::sqrt(3.0)) / 2.0, 1e-12);
}

TEST(StopRamp, DeceleratesToRestWithinLimits) {
  Rng rng(testing::test_seed(), 0, 5);
  for (int i = 0; i < 1000; ++i) {
    const double q = rng.uniform(-1, 1), v = rng.uniform(-kArm.qd_max, kArm.qd_max);
    const StopRamp s = plan_stop(q, v, kArm);
    EXPECT_NEAR(s.t_stop, std::abs(v) / kArm.qdd_max, 1e-15);
    EXPECT_EQ(s.velocity(s.t_stop), 0.0);
    EXPECT_EQ(s.velocity(s.t_stop + 1.0), 0.0);
    EXPECT_NEAR(s.final_position(), q + v * std::abs(v) / (2 * kArm.qdd_max), 1e-12);
    double prev = std::abs(v);
    for (int k = 0; k <= 50; ++k) {
      const double t = s.t_stop * k / 50.0;
      EXPECT_LE(std::abs(s.acceleration(t)), kArm.qdd_max);
      EXPECT_LE(std::abs(s.velocity(t)), prev + 1e-15);
      prev = std::abs(s.velocity(t));
    }
  }
}

TEST(CatchTrajectory, RampsThenStopsForAllJoints) {
  const RobotModel& m = testing::robot();
  JointVector qf = m.q_start;
  qf[0] += 0.2;
  qf[kBaseX] += 0.1;
  const auto r = plan_catch_trajectory(m, m.q_start, JointVector::Zero(), qf, 0.6);
  ASSERT_EQ(r.status, RampStatus::Ok);
  JointVector q, qd, qdd;
  r.trajectory.sample(0.6, q, qd, qdd);
  EXPECT_LT((q - qf).norm(), 1e-12);
  r.trajectory.sample(5.0, q, qd, qdd);
  EXPECT_EQ(qd.norm(), 0.0);
  EXPECT_TRUE(r.trajectory.stops_within_limits(m));
  qf[1] += 3.0;
  const auto bad = plan_catch_trajectory(m, m.q_start, JointVector::Zero(), qf, 0.6);
  EXPECT_NE(bad.status, RampStatus::Ok);
  EXPECT_EQ(bad.failed_joint, 1);
}

// ---- Matched ramps: accelerate, cruise, and arrive at a chosen velocity ----

TEST(MatchedRamp, ArrivesAtThePositionAndVelocityWithinLimits) {
  Rng rng(testing::test_seed(), 0, 11);
  const int count = testing::scaled(20000);
  int planned = 0;
  for (int i = 0; i < count; ++i) {
    const JointLimits lim{-10, 10, rng.uniform(0.2, 2.0), rng.uniform(0.5, 10.0)};
    const double q0 = rng.uniform(-1, 1), v0 = rng.uniform(-lim.qd_max, lim.qd_max);
    const double vf = rng.uniform(-lim.qd_max, lim.qd_max), tf = rng.uniform(0.02, 1.5);
    const ReachInterval reach = matched_reach_interval(q0, v0, vf, tf, lim);
    if (reach.lo > reach.hi) {
      EXPECT_GT(std::abs(vf - v0), lim.qdd_max * tf * (1 - 1e-12)) << "empty only when v_f is out of reach";
      continue;
    }
    ++planned;
    // The ends, and a point between.
    for (const double qf : {reach.lo, reach.hi, rng.uniform(reach.lo, reach.hi)}) {
      const RampResult r = plan_matched_ramp(q0, v0, qf, vf, tf, lim);
      ASSERT_EQ(r.status, RampStatus::Ok) << "q0=" << q0 << " v0=" << v0 << " qf=" << qf << " vf=" << vf << " tf=" << tf;
      const Ramp& p = r.ramp;
      EXPECT_NEAR(p.position(tf), qf, 1e-9);
      EXPECT_NEAR(p.velocity(tf), vf, 1e-9);
      EXPECT_NEAR(p.final_velocity(), vf, 1e-9);
      EXPECT_EQ(p.position(0.0), q0);
      for (int k = 0; k <= 40; ++k) {
        const double t = tf * k / 40.0;
        EXPECT_LE(std::abs(p.velocity(t)), lim.qd_max * (1 + 1e-12));
        EXPECT_LE(std::abs(p.acceleration(t)), lim.qdd_max);
      }
      // The velocity is the position's derivative: no jump between the phases.
      const double h = 1e-7;
      for (const double t : {0.5 * p.t_accel, 0.5 * (p.t_accel + std::min(p.t_match, tf)), 0.5 * (std::min(p.t_match, tf) + tf)})
        if (t > h && t < tf - h) {
          EXPECT_NEAR((p.position(t + h) - p.position(t - h)) / (2 * h), p.velocity(t), 1e-5);
        }
    }
    // Just beyond either end is refused.
    const double out = 1e-6 * (1 + std::abs(reach.hi - reach.lo));
    EXPECT_NE(plan_matched_ramp(q0, v0, reach.hi + out, vf, tf, lim).status, RampStatus::Ok);
    EXPECT_NE(plan_matched_ramp(q0, v0, reach.lo - out, vf, tf, lim).status, RampStatus::Ok);
    // Leaving the final velocity free reaches at least as far (the paper's ramp is the widest).
    const ReachInterval free = reach_interval(q0, v0, tf, lim);
    EXPECT_LE(free.lo, reach.lo + 1e-12);
    EXPECT_GE(free.hi, reach.hi - 1e-12);
  }
  EXPECT_GT(planned, count / 4);
}

TEST(MatchedRamp, AFinalVelocityAboveTheLimitIsRefused) {
  EXPECT_GT(matched_reach_interval(0, 0, 1.01 * kArm.qd_max, 1.0, kArm).lo,
            matched_reach_interval(0, 0, 1.01 * kArm.qd_max, 1.0, kArm).hi);
  EXPECT_EQ(plan_matched_ramp(0, 0, 0.1, 1.01 * kArm.qd_max, 1.0, kArm).status, RampStatus::CruiseTooFast);
  EXPECT_EQ(plan_matched_ramp(0, 0, 0.1, 0.5, std::nan(""), kArm).status, RampStatus::InvalidInput);
}

TEST(MatchedRamp, TheVelocityCapIsExactlyWhenNoRampArrives) {
  // match_catch refuses a share on matched_velocity_capped before it asks for the reach, so the cap
  // must be exact both ways: capped only when physics forbids it (|v_f| over the limit, or more
  // change than qdd_max t_f allows), and otherwise a ramp within the limits arrives at v_f.
  Rng rng(testing::test_seed(), 0, 13);
  const int count = testing::scaled(20000);
  int capped = 0;
  for (int i = 0; i < count; ++i) {
    const JointLimits lim{-10, 10, rng.uniform(0.2, 2.0), rng.uniform(0.5, 10.0)};
    const double q0 = rng.uniform(-1, 1), v0 = rng.uniform(-lim.qd_max, lim.qd_max), tf = rng.uniform(0.02, 1.5);
    const double vf = rng.uniform(-1.5 * lim.qd_max, 1.5 * lim.qd_max);
    const ReachInterval reach = matched_reach_interval(q0, v0, vf, tf, lim);
    if (matched_velocity_capped(v0, vf, tf, lim)) {
      ++capped;
      EXPECT_TRUE(std::abs(vf) > lim.qd_max || std::abs(vf - v0) > lim.qdd_max * tf * (1 - 1e-12))
          << "v0=" << v0 << " vf=" << vf << " tf=" << tf;
      EXPECT_GT(reach.lo, reach.hi);
      continue;
    }
    ASSERT_LE(reach.lo, reach.hi) << "v0=" << v0 << " vf=" << vf << " tf=" << tf;
    const RampResult r = plan_matched_ramp(q0, v0, 0.5 * (reach.lo + reach.hi), vf, tf, lim);
    ASSERT_EQ(r.status, RampStatus::Ok);
    EXPECT_NEAR(r.ramp.velocity(tf), vf, 1e-9);
    EXPECT_LE(std::abs(r.ramp.accel), lim.qdd_max);
    EXPECT_LE(std::abs(r.ramp.accel_match), lim.qdd_max);
    EXPECT_LE(std::abs(r.ramp.v_cruise), lim.qd_max * (1 + 1e-12));
  }
  EXPECT_GT(capped, count / 10);
  EXPECT_LT(capped, count * 9 / 10);
}

TEST(MatchedRamp, WithTheCruisesOwnVelocityItIsThePapersRamp) {
  // Asked to arrive at the velocity the paper's ramp cruises at, the matched ramp is that ramp.
  Rng rng(testing::test_seed(), 0, 12);
  for (int i = 0; i < 500; ++i) {
    const double q0 = rng.uniform(-1, 1), v0 = rng.uniform(-kArm.qd_max, kArm.qd_max), tf = rng.uniform(0.1, 1.0);
    const ReachInterval reach = reach_interval(q0, v0, tf, kArm);
    const double qf = rng.uniform(reach.lo, reach.hi);
    const RampResult paper = plan_ramp(q0, v0, qf, tf, kArm);
    ASSERT_EQ(paper.status, RampStatus::Ok);
    const RampResult m = plan_matched_ramp(q0, v0, qf, paper.ramp.v_cruise, tf, kArm);
    ASSERT_EQ(m.status, RampStatus::Ok);
    EXPECT_NEAR(m.ramp.v_cruise, paper.ramp.v_cruise, 1e-6);
    for (int k = 0; k <= 20; ++k) EXPECT_NEAR(m.ramp.position(tf * k / 20.0), paper.ramp.position(tf * k / 20.0), 1e-9);
  }
}

// ---- Soft hands ----

TEST(SoftStop, EveryJointStopsTogetherWithinItsLimits) {
  const RobotModel& m = testing::robot();
  Rng rng(testing::test_seed(), 0, 13);
  for (int i = 0; i < 500; ++i) {
    JointVector q = m.q_start, qd;
    for (int j = 0; j < kDof; ++j) qd[j] = rng.uniform(-m.limits(j).qd_max, m.limits(j).qd_max);
    const double softness = rng.uniform(0.05, 1.0);
    const auto stops = plan_soft_stop(m, q, qd, softness);
    double t_min = 0.0;
    for (int j = 0; j < kDof; ++j) t_min = std::max(t_min, std::abs(qd[j]) / m.limits(j).qdd_max);
    const double T = stops[0].t_stop;
    EXPECT_GE(T, t_min * (1 - 1e-12));
    EXPECT_LE(T, t_min / softness * (1 + 1e-12));
    for (int j = 0; j < kDof; ++j) {
      const StopRamp& s = stops[static_cast<std::size_t>(j)];
      EXPECT_EQ(s.t_stop, T) << "one common time";
      EXPECT_LE(std::abs(s.decel), m.limits(j).qdd_max * (1 + 1e-12));
      EXPECT_NEAR(s.velocity(T), 0.0, 1e-12);
      // The velocity keeps its direction: each joint's is the same fraction of its start.
      if (qd[j] != 0.0) {
        EXPECT_NEAR(s.velocity(0.4 * T) / qd[j], 0.6, 1e-12);
      }
      EXPECT_GE(s.final_position(), m.limits(j).q_min - 1e-12);
      EXPECT_LE(s.final_position(), m.limits(j).q_max + 1e-12);
    }
  }
}

TEST(SoftStop, UsesOnlyTheReachLeftBeforeALimit) {
  const RobotModel& m = testing::robot();
  JointVector q = m.q_start, qd = JointVector::Zero();
  q[kBaseX] = m.limits(kBaseX).q_max - 0.3;  // 30 cm of travel left
  qd[kBaseX] = 0.6;                           // the hardest stop takes 0.4 s and 12 cm
  qd[0] = 0.1;
  const auto stops = plan_soft_stop(m, q, qd, 0.01);  // as soft as asked: 40 s, far beyond the reach
  EXPECT_NEAR(stops[kBaseX].final_position(), m.limits(kBaseX).q_max, 1e-12);
  EXPECT_NEAR(stops[0].t_stop, 2 * 0.3 / 0.6, 1e-12);
  // With less room than even the hardest stop needs, the hardest stop (Table II first).
  q[kBaseX] = m.limits(kBaseX).q_max - 0.05;
  EXPECT_NEAR(plan_soft_stop(m, q, qd, 0.01)[0].t_stop, 0.6 / m.limits(kBaseX).qdd_max, 1e-12);
}

TEST(CatchTrajectory, MatchedRampsThenSoftHands) {
  const RobotModel& m = testing::robot();
  JointVector qf = m.q_start, vf = JointVector::Zero();
  qf[0] += 0.2;
  qf[2] -= 0.1;
  vf[0] = 0.4;
  vf[2] = -0.3;
  const auto r = plan_catch_trajectory(m, m.q_start, JointVector::Zero(), qf, 0.6, &vf, 1.0);
  ASSERT_EQ(r.status, RampStatus::Ok);
  JointVector q, qd, qdd;
  r.trajectory.sample(0.6, q, qd, qdd);
  EXPECT_LT((q - qf).norm(), 1e-9);
  EXPECT_LT((qd - vf).norm(), 1e-9);
  r.trajectory.sample(0.6 + 0.5 * r.trajectory.stops[0].t_stop, q, qd, qdd);
  EXPECT_NEAR(qd[0] / vf[0], 0.5, 1e-9);
  EXPECT_NEAR(qd[2] / vf[2], 0.5, 1e-9);
  // Cut short by the ball's arrival: the stop starts from the state there, continuous.
  CatchTrajectory early = r.trajectory;
  early.stop_at(0.5, m);
  JointVector q_cut, qd_cut;
  r.trajectory.sample(0.5, q_cut, qd_cut, qdd);
  early.sample(0.5 + 1e-12, q, qd, qdd);
  EXPECT_LT((q - q_cut).norm(), 1e-9);
  EXPECT_LT((qd - qd_cut).norm(), 1e-9);
  early.sample(10.0, q, qd, qdd);
  EXPECT_EQ(qd.norm(), 0.0);
}

}  // namespace
}  // namespace catchsim
