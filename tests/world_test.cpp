#include "catchsim/throws/random.hpp"
#include "catchsim/sim/robot_description.hpp"
#include "catchsim/sim/trial.hpp"
#include "catchsim/sim/world.hpp"
#include "catchsim/planners/ball.hpp"
#include "catchsim/robot/controller.hpp"
#include "catchsim/robot/kinematics.hpp"
#include "catchsim/robot/trapezoid.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace catchsim {
namespace {

double frame_error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm() + (a.linear() - b.linear()).norm();
}

// One source of truth: every link frame that the analytic FK also computes agrees with Bullet's.
TEST(World, UrdfInBulletAgreesWithAnalyticKinematics) {
  const RobotModel& m = testing::robot();
  const RobotDescription& d = testing::robot_description();
  World world(d, m, WorldParams{});
  const char* arm_links[kArmDof] = {"shoulder_link", "upper_arm_link", "forearm_link",
                                    "wrist_1_link", "wrist_2_link", "wrist_3_link"};
  Rng rng(testing::test_seed(), 0, 7);
  double worst = 0.0;
  for (int trial = 0; trial < testing::scaled(500); ++trial) {
    JointVector q;
    for (int i = 0; i < kArmDof; ++i) q[i] = rng.uniform(-kPi, kPi);
    q[kBaseX] = rng.uniform(-1.9, 1.9);
    q[kBaseY] = rng.uniform(-1.9, 1.9);
    world.set_robot_state(q, JointVector::Zero());
    const auto D = dh_frames_in_world(m, q);
    for (int i = 0; i < kArmDof; ++i) {
      // URDF link L_i = D_{i-1} Rz(q_i).
      Eigen::Isometry3d L = D[static_cast<std::size_t>(i)];
      L.rotate(Eigen::AngleAxisd(q[i], Eigen::Vector3d::UnitZ()));
      const double e = frame_error(world.link_frame(d.link_index(arm_links[i])), L);
      worst = std::max(worst, e);
      ASSERT_LT(e, 1e-9) << arm_links[i] << " trial " << trial;
    }
    const double e_cup = frame_error(world.link_frame(d.link_index("cup")), D[6]);
    ASSERT_LT(e_cup, 1e-9) << "cup (flange) trial " << trial;
    const double e_arm = frame_error(world.link_frame(d.link_index("arm_base")), arm_in_world(m, q[kBaseX], q[kBaseY]));
    ASSERT_LT(e_arm, 1e-9) << "arm_base trial " << trial;
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    base.translation() = Eigen::Vector3d(q[kBaseX], q[kBaseY], 0.0);
    ASSERT_LT(frame_error(world.link_frame(d.link_index("base_link")), base), 1e-9);
    worst = std::max({worst, e_cup, e_arm});
  }
  std::printf("worst link frame error: %.3g\n", worst);
}

TEST(World, UrdfJointStopsHoldTheConfiguredLimits) {
  // The physics' stops are the hardware's (the arm's working range, links.json); the planner's
  // limits lie within them, and the base's are its own.
  const RobotModel& m = testing::robot();
  const RobotDescription& d = testing::robot_description();
  for (int k = 0; k < kDof; ++k) {
    const JointInfo& info = m.joints[static_cast<std::size_t>(k)];
    const int j = d.joint_index(info.name);
    ASSERT_GE(j, 0) << info.name;
    EXPECT_LE(d.joints[static_cast<std::size_t>(j)].lower, info.limits.q_min) << info.name;
    EXPECT_GE(d.joints[static_cast<std::size_t>(j)].upper, info.limits.q_max) << info.name;
    if (k >= kArmDof) {
      EXPECT_NEAR(d.joints[static_cast<std::size_t>(j)].lower, info.limits.q_min, 1e-12) << info.name;
      EXPECT_NEAR(d.joints[static_cast<std::size_t>(j)].upper, info.limits.q_max, 1e-12) << info.name;
    }
    EXPECT_NEAR(d.joints[static_cast<std::size_t>(j)].velocity, info.limits.qd_max, 1e-12) << info.name;
  }
}

// A joint's stop joins Bullet's world only while the joint is at or past it (World::update_limits):
// the base driven at full speed into its stop is held there, and driven back it leaves it freely.
TEST(World, AJointDrivenIntoItsStopIsHeldThereAndLeavesItFreely) {
  const RobotModel& m = testing::robot();
  const RobotDescription& d = testing::robot_description();
  World world(d, m, WorldParams{});
  const double upper = d.joints[static_cast<std::size_t>(d.joint_index("base_x"))].upper;
  JointVector q = m.q_start, qd = JointVector::Zero();
  q[kArmDof] = upper - 0.05;
  world.set_robot_state(q, qd);
  world.set_ball_state(Eigen::Vector3d(0, 0, -10), Eigen::Vector3d::Zero());
  qd[kArmDof] = m.limits(kArmDof).qd_max;
  double furthest = -INFINITY;
  for (int i = 0; i < 300; ++i) {
    world.command_velocities(qd);
    world.step();
    furthest = std::max(furthest, world.joint_positions()[kArmDof]);
  }
  EXPECT_GT(world.joint_positions()[kArmDof], upper - 0.002) << "it reached the stop";
  EXPECT_LT(furthest, upper + 0.005) << "and went no further";
  const double held = world.joint_positions()[kArmDof];
  qd[kArmDof] = -qd[kArmDof];
  for (int i = 0; i < 200; ++i) {
    world.command_velocities(qd);
    world.step();
  }
  EXPECT_LT(world.joint_positions()[kArmDof], held - 0.1) << "back off the stop at the commanded speed";
}

/// One physics step of the robot alone from (q, qd) towards `command`; its joint velocities after.
JointVector one_step(bool direct, const JointVector& q, const JointVector& qd, const JointVector& command,
                     JointVector* efforts = nullptr, bool* at_effort_limit = nullptr) {
  WorldParams p;
  p.contact.direct_motors = direct;
  World world(testing::robot_description(), testing::robot(), p);
  world.set_robot_state(q, qd);
  world.command_velocities(command);
  world.step();
  if (efforts != nullptr) *efforts = world.last_peak_efforts();
  if (at_effort_limit != nullptr) *at_effort_limit = world.last_step_at_effort_limit();
  return world.joint_velocities();
}

// With nothing touching the arm and no joint at its stop, each motor's torque is the arm's inverse
// dynamics for the acceleration that reaches its target in the step, and the joints land on their
// targets (InverseDynamics.* checks that Bullet's forward pass would too), where the solver's
// rows, from a cold start, stop short by their iterations' shortfall (mrad/s); both need much the
// same torques. A step that would need more than a joint's effort solves the rows, and the world
// reports its motor at the limit.
TEST(World, DirectMotorsReachTheirTargetsAndFallBackToRowsPastTheirEffort) {
  const RobotModel& m = testing::robot();
  const RobotDescription& d = testing::robot_description();
  const double h = WorldParams{}.contact.physics_dt;
  Rng rng(testing::test_seed(), 0, 11);
  double worst_direct = 0.0, worst_rows = 0.0, worst_effort_share = 0.0;
  for (int trial = 0; trial < testing::scaled(50); ++trial) {
    JointVector q, qd, command;
    for (int k = 0; k < kDof; ++k) {
      const JointLimits& L = m.limits(k);
      const double margin = 0.1 * (L.q_max - L.q_min);
      q[k] = rng.uniform(L.q_min + margin, L.q_max - margin);
      qd[k] = rng.uniform(-0.5, 0.5) * L.qd_max;
      command[k] = qd[k] + rng.uniform(-1.0, 1.0) * L.qdd_max * h;
    }
    JointVector direct_efforts, rows_efforts;
    bool direct_at_limit = true, rows_at_limit = true;
    const JointVector direct = one_step(true, q, qd, command, &direct_efforts, &direct_at_limit);
    const JointVector rows = one_step(false, q, qd, command, &rows_efforts, &rows_at_limit);
    EXPECT_FALSE(direct_at_limit) << "a step within Table II's acceleration needs less than any effort";
    EXPECT_FALSE(rows_at_limit);
    worst_direct = std::max(worst_direct, (direct - command).cwiseAbs().maxCoeff());
    worst_rows = std::max(worst_rows, (rows - command).cwiseAbs().maxCoeff());
    for (int k = 0; k < kDof; ++k) {
      const std::string& name = m.joints[static_cast<std::size_t>(k)].name;
      const double effort = d.joints[static_cast<std::size_t>(d.joint_index(name))].effort;
      ASSERT_LE(direct_efforts[k], effort) << name;
      worst_effort_share = std::max(worst_effort_share, std::abs(direct_efforts[k] - rows_efforts[k]) / effort);
    }
  }
  std::printf("largest velocity error after one step: direct %.3g, rows %.3g rad/s or m/s; largest effort "
              "difference %.3g of the joint's effort\n",
              worst_direct, worst_rows, worst_effort_share);
  EXPECT_LT(worst_direct, 1e-12) << "on the targets";
  EXPECT_LT(worst_rows, 1e-2) << "the rows approach the same targets";
  EXPECT_LT(worst_effort_share, 0.05) << "with much the same torques";

  // The shoulder commanded from rest to its top speed in one step needs far more than its effort.
  const JointVector q = m.q_start, qd = JointVector::Zero();
  JointVector command = JointVector::Zero();
  command[1] = m.limits(1).qd_max;
  bool at_limit = false;
  const JointVector direct = one_step(true, q, qd, command, nullptr, &at_limit), rows = one_step(false, q, qd, command);
  EXPECT_LT(direct[1], 0.5 * command[1]) << "bounded by the effort";
  EXPECT_TRUE(at_limit) << "and the world says its motor was at its limit";
  for (int k = 0; k < kDof; ++k) EXPECT_EQ(direct[k], rows[k]) << "the rows, bit for bit, joint " << k;
}

/// What holding a resting ball leaves: the joints, the motors' last efforts and how many physics
/// steps solved the motors directly.
struct Hold {
  JointVector q, efforts;
  long direct_steps;
  JointVector weight;  ///< the ball's weight on each joint at the end, were it at rest in the cup
};

/// The ball set down at rest on the cup's bottom (or none), the arm held by PD at its start for
/// 1.5 s.
Hold hold_a_resting_ball(bool direct, bool ball = true) {
  const RobotModel& m = testing::robot();
  TrialConfig c;
  testing::use_ball_and_cup(c);
  c.world.contact.direct_motors = direct;
  const RobotDescription d = testing::robot_with_cup(c);
  World world(d, m, c.world);
  const int cup = d.link_index("cup");
  const Eigen::Isometry3d X_WC = world.link_frame(cup);
  const Eigen::Vector3d axis = X_WC.linear().col(2);
  world.set_ball_state(ball ? Eigen::Vector3d(X_WC * Eigen::Vector3d(0, 0, c.cup.shape.bottom) + axis * c.world.ball.radius)
                            : Eigen::Vector3d(0, 0, -10),
                       Eigen::Vector3d::Zero());
  for (int k = 0; k < 1500; ++k) {
    world.command_velocities(
        pd_velocity_command(m, PdGains{}, m.q_start, JointVector::Zero(), world.joint_positions(), world.joint_velocities()));
    world.step();
    EXPECT_TRUE(!ball || world.ball_contacts().robot) << "the ball stays on the cup, step " << k;
  }
  Hold hold{world.joint_positions(), world.last_peak_efforts(), world.direct_motor_steps(), JointVector::Zero()};
  // m g dz/dq of the ball's centre carried by the cup, by central differences.
  const Eigen::Vector3d p_C = world.link_frame(cup).inverse() * world.ball_position();
  for (int k = 0; k < kDof; ++k) {
    const double e = 1e-6;
    double z[2];
    for (int side = 0; side < 2; ++side) {
      JointVector q = hold.q;
      q[k] += side == 0 ? e : -e;
      world.set_robot_state(q, JointVector::Zero());
      z[side] = (world.link_frame(cup) * p_C).z();
    }
    hold.weight[k] = c.world.ball.mass * kGravity * (z[0] - z[1]) / (2 * e);
  }
  return hold;
}

// A ball at rest on a link closes on it no faster than Bullet's restitution threshold, and its
// weight needs a small part of any joint's effort: the motors hold the arm at their targets, and
// the ball's contact is solved against links that move so and take no impulse. Settled (1.5 s),
// the motors then carry the ball's weight as statics says (m g dz/dq of its centre), where rows,
// whose iterations do not converge on the coupled problem, are off by several per cent. The joints
// hold within microradians of the rows' hold (without the ball the two hold alike to 1e-8).
TEST(World, ARestingBallKeepsTheMotorsDirectAndTheArmWhereRowsHoldIt) {
  const Hold direct = hold_a_resting_ball(true), rows = hold_a_resting_ball(false);
  const Hold free_direct = hold_a_resting_ball(true, false), free_rows = hold_a_resting_ball(false, false);
  const JointVector statics = direct.weight.cwiseAbs();
  const double held_error = ((direct.efforts - free_direct.efforts).cwiseAbs() - statics).cwiseAbs().maxCoeff();
  const double rows_error = ((rows.efforts - free_rows.efforts).cwiseAbs() - statics).cwiseAbs().maxCoeff();
  std::printf("a resting ball held 1500 steps: %ld physics steps direct; joints %.3g rad from the rows' hold (%.3g "
              "without the ball); the ball's weight on the joints off statics by %.3g N m held, %.3g by rows "
              "(largest %.4g)\n",
              direct.direct_steps, (direct.q - rows.q).cwiseAbs().maxCoeff(),
              (free_direct.q - free_rows.q).cwiseAbs().maxCoeff(), held_error, rows_error, statics.maxCoeff());
  EXPECT_GT(direct.direct_steps, 1490) << "all but the settling steps";
  EXPECT_EQ(rows.direct_steps, 0);
  EXPECT_LT((direct.q - rows.q).cwiseAbs().maxCoeff(), 2e-5);
  EXPECT_LT((free_direct.q - free_rows.q).cwiseAbs().maxCoeff(), 1e-8);
  // The ball's 0.57 N some 0.7 m from the elbow.
  EXPECT_GT(statics.maxCoeff(), 0.3);
  EXPECT_LT(held_error, 1e-4 * statics.maxCoeff());
}

// A joint whose effort holds the arm but not the arm and the ball: the held step is solved again
// as rows, and is the rows' own step bit for bit, for as long as the arm's motion needs more.
TEST(World, AHeldBallPastAnEffortIsSolvedAgainAsRows) {
  const Hold free = hold_a_resting_ball(true, false), ball = hold_a_resting_ball(true);
  int loaded = 0;
  for (int k = 0; k < kDof; ++k) loaded = std::abs(ball.weight[k]) > std::abs(ball.weight[loaded]) ? k : loaded;
  const RobotModel& m = testing::robot();
  TrialConfig c;
  testing::use_ball_and_cup(c);
  RobotDescription d = testing::robot_with_cup(c);
  const std::string joint = m.joints[static_cast<std::size_t>(loaded)].name;
  d.joints[static_cast<std::size_t>(d.joint_index(joint))].effort =
      std::abs(free.efforts[loaded]) + 0.5 * std::abs(ball.weight[loaded]);
  // With the solver's warm start too, since the step set back includes the contacts' last impulses.
  for (const bool warm_start : {false, true}) {
    c.world.contact.warm_start = warm_start;
    std::vector<std::unique_ptr<World>> worlds;
    for (const bool direct : {true, false}) {
      c.world.contact.direct_motors = direct;
      worlds.push_back(std::make_unique<World>(d, m, c.world));
    }
    const int cup = d.link_index("cup");
    const Eigen::Isometry3d X_WC = worlds[0]->link_frame(cup);
    for (auto& w : worlds)
      // Set down at 0.1 m/s, below the restitution threshold: from the first step the ball presses
      // on the cup with more than its weight.
      w->set_ball_state(X_WC * Eigen::Vector3d(0, 0, c.cup.shape.bottom) + X_WC.linear().col(2) * c.world.ball.radius,
                        -0.1 * X_WC.linear().col(2));
    int same = 0;
    for (; same < 300; ++same) {
      for (auto& w : worlds) {
        w->command_velocities(pd_velocity_command(m, PdGains{}, m.q_start, JointVector::Zero(), w->joint_positions(),
                                                  w->joint_velocities()));
        w->step();
      }
      if (worlds[0]->direct_motor_steps() > 0) break;
      ASSERT_EQ(worlds[0]->joint_positions(), worlds[1]->joint_positions()) << "step " << same;
      ASSERT_EQ(worlds[0]->joint_velocities(), worlds[1]->joint_velocities()) << "step " << same;
      ASSERT_EQ(worlds[0]->ball_position(), worlds[1]->ball_position()) << "step " << same;
      ASSERT_EQ(worlds[0]->ball_velocity(), worlds[1]->ball_velocity()) << "step " << same;
      ASSERT_EQ(worlds[0]->last_peak_efforts(), worlds[1]->last_peak_efforts()) << "step " << same;
    }
    std::printf("%s's effort at the arm's need and half the ball's weight, warm start %d: %d steps solved again as "
                "rows, each the rows' own\n",
                joint.c_str(), warm_start, same);
    EXPECT_GE(same, 20);
  }
}

TEST(World, FreeBallFlightMatchesTheClosedForm) {
  WorldParams params;
  World world(testing::robot_description(), testing::robot(), params);
  // Far from the robot so that nothing is touched.
  const Eigen::Vector3d p0(-20, 20, 3), v0(2, -1, 4);
  world.set_ball_state(p0, v0);
  double worst = 0.0;
  for (int k = 1; k <= 800; ++k) {
    world.step();
    const double t = k * params.dt;
    const BallParabola exact = BallParabola::ballistic(p0, v0);
    worst = std::max(worst, (world.ball_position() - exact.position(t)).norm());
  }
  std::printf("free flight, 0.8 s at 1 kHz: worst error %.3g m\n", worst);
  EXPECT_LT(worst, 1e-9);
  EXPECT_LT((world.ball_velocity() - BallParabola::ballistic(p0, v0).velocity(0.8)).norm(), 1e-9);
}

TEST(World, DragShortensTheRange) {
  WorldParams with_drag;
  with_drag.ball.drag = true;
  World a(testing::robot_description(), testing::robot(), WorldParams{});
  World b(testing::robot_description(), testing::robot(), with_drag);
  const Eigen::Vector3d p0(-20, 20, 1.5), v0(5, 0, 3);
  a.set_ball_state(p0, v0);
  b.set_ball_state(p0, v0);
  for (int k = 0; k < 700; ++k) {
    a.step();
    b.step();
  }
  const double range_free = a.ball_position().x() - p0.x();
  const double range_drag = b.ball_position().x() - p0.x();
  EXPECT_LT(range_drag, range_free - 0.05);
  EXPECT_GT(range_drag, 0.8 * range_free);
}

TEST(World, MagnusForceCurvesTheFlightAsItsOde) {
  // A ball spun at 100 rad/s about the vertical curves sideways; Bullet's flight against
  // dv/dt = g + c (omega x v) / m integrated finely (RK4, 10 us), far from the robot.
  WorldParams params;
  params.ball.spin = Eigen::Vector3d(0, 0, 100);
  params.ball.magnus = true;
  World spun(testing::robot_description(), testing::robot(), params);
  World plain(testing::robot_description(), testing::robot(), WorldParams{});
  const Eigen::Vector3d p0(-20, 20, 1.5), v0(5, 0, 3);
  spun.set_ball_state(p0, v0, params.ball.spin);
  plain.set_ball_state(p0, v0, params.ball.spin);
  const BallParams& b = params.ball;
  const double c = b.lift_slope * 0.5 * b.air_density * kPi * b.radius * b.radius * b.radius / b.mass;
  const Eigen::Vector3d g(0, 0, -kGravity), w = b.spin;
  auto accel = [&](const Eigen::Vector3d& v) -> Eigen::Vector3d { return g + c * w.cross(v); };
  Eigen::Vector3d p = p0, v = v0;
  const double h = 1e-5;
  for (int k = 0; k < 70000; ++k) testing::rk4_step(p, v, h, accel);  // 0.7 s
  for (int k = 0; k < 700; ++k) {
    spun.step();
    plain.step();
  }
  const double sideways = spun.ball_position().y() - p0.y();
  std::printf("spin 100 rad/s: %.1f mm sideways after 0.7 s (the ODE %.1f mm); %.2e m from it\n", 1e3 * sideways,
              1e3 * (p.y() - p0.y()), (spun.ball_position() - p).norm());
  EXPECT_GT(sideways, 0.05) << "omega_z x v_x points along +y";
  EXPECT_LT((spun.ball_position() - p).norm(), 2e-3);
  EXPECT_NEAR(plain.ball_position().y(), p0.y(), 1e-12) << "spin without the Magnus force changes nothing";
}

}  // namespace
}  // namespace catchsim

namespace catchsim {
namespace {

// PD -> velocity commands -> Bullet joint motors tracks a catch trajectory (ramp, then stop).
TEST(World, PdThroughJointMotorsTracksATrapezoidalReference) {
  const RobotModel& m = testing::robot();
  WorldParams params;
  World world(testing::robot_description(), m, params);
  JointVector q_f = m.q_start;
  q_f[0] += 0.45;
  q_f[1] -= 0.35;
  q_f[2] += 0.40;
  q_f[3] -= 0.50;
  q_f[4] += 0.50;
  q_f[kBaseX] += 0.25;
  q_f[kBaseY] -= 0.20;
  const double t_f = 0.6;
  const CatchTrajectoryResult ref = plan_catch_trajectory(m, m.q_start, JointVector::Zero(), q_f, t_f);
  ASSERT_EQ(ref.status, RampStatus::Ok);
  const PdGains gains;
  JointVector worst = JointVector::Zero();
  for (int k = 0; k < 1500; ++k) {
    JointVector q_ref, qd_ref, qdd_ref;
    ref.trajectory.sample(world.time(), q_ref, qd_ref, qdd_ref);
    const JointVector q = world.joint_positions(), qd = world.joint_velocities();
    worst = worst.cwiseMax((q - q_ref).cwiseAbs());
    world.command_velocities(pd_velocity_command(m, gains, q_ref, qd_ref, q, qd));
    world.step();
    ASSERT_TRUE(world.state_finite());
  }
  std::printf("worst tracking error per joint:");
  for (int i = 0; i < kDof; ++i) std::printf(" %.4f", worst[i]);
  std::printf(" (rad, m)\n");
  // Stated bound: 2e-3 rad on the arm, 2e-3 m on the base, over the ramp and the stop
  // (measured: about 2e-4 on every joint).
  for (int i = 0; i < kArmDof; ++i) EXPECT_LT(worst[i], 2e-3) << "joint " << i;
  EXPECT_LT(worst[kBaseX], 2e-3);
  EXPECT_LT(worst[kBaseY], 2e-3);
}

TEST(World, NanCommandIsDetectedAsNonFiniteState) {
  const RobotModel& m = testing::robot();
  World world(testing::robot_description(), m, WorldParams{});
  JointVector cmd = JointVector::Zero();
  cmd[2] = std::nan("");
  world.command_velocities(cmd);
  bool detected = false;
  for (int k = 0; k < 5 && !detected; ++k) {
    world.step();
    detected = !world.state_finite();
  }
  EXPECT_TRUE(detected);
}

/// A ball dropped down the cup's axis onto its bottom at `speed`, the robot held at its start pose.
struct Drop {
  double penetration = 0.0;   ///< deepest, m
  double restitution = 0.0;   ///< the ball's speed off the cup, relative to it, over its speed on
};

Drop drop_into_cup(double speed, double phase, const TrialConfig& config, const WorldParams& params) {
  const RobotModel& m = testing::robot();
  const RobotDescription d = testing::robot_with_cup(config);
  World world(d, m, params);
  const int cup = d.link_index("cup");
  const Eigen::Isometry3d X_WC = world.link_frame(cup);
  const Eigen::Vector3d axis = X_WC.linear().col(2), bottom = X_WC * Eigen::Vector3d(0, 0, 0.005);
  // The gap at release varies with the phase, so the impact falls at another point of a step.
  const double gap = 0.02 + phase * speed * params.dt;
  world.set_ball_state(bottom + axis * (params.ball.radius + gap), -speed * axis);
  Drop out;
  double v_in = 0.0;
  bool hit = false, done = false;
  auto relative_speed = [&] {
    return (world.ball_velocity() - world.link_point_velocity(cup, world.ball_position())).dot(axis);
  };
  // Measured physics step by physics step, as the fastest the ball moves off the cup bottom before
  // gravity starts to slow it: a contact that stops the ball dead reads 0, one that pushes it out
  // over several steps reads high.
  world.set_physics_step_observer([&](const BallContacts& c) {
    if (done) return;
    const bool touching = c.robot || c.robot_impulse;
    if (!hit && !touching) v_in = -relative_speed();
    if (!touching && !hit) return;
    hit = true;
    const double e = relative_speed() / v_in;
    done = out.restitution > 0.0 && e < out.restitution;
    out.restitution = std::max(out.restitution, e);
  });
  for (int k = 0; k < 200 && !done; ++k) {
    world.command_velocities(JointVector::Zero());
    world.step();
    out.penetration = std::max(out.penetration, world.ball_contacts().penetration);
  }
  EXPECT_TRUE(done) << "the ball never came off the cup bottom";
  return out;
}

// With Bullet's defaults at 1 kHz the ball sank 5.6 mm into the cup bottom at 8 m/s and was pushed
// back out; the contact model keeps it within 1 mm, rebounding at the configured restitution.
TEST(World, TheBallDroppedIntoTheCupReboundsAtItsRestitution) {
  TrialConfig c;
  testing::use_ball_and_cup(c);
  const WorldParams& params = c.world;
  const double configured = c.cup.surface.restitution;
  double e_lo = 1.0, e_hi = 0.0, deepest_here = 0.0;
  for (const double speed : {2.0, 4.0, 6.0, 8.0})
    for (const double phase : {0.0, 0.3, 0.55, 0.8}) {
      const Drop d = drop_into_cup(speed, phase, c, params);
      e_lo = std::min(e_lo, d.restitution);
      e_hi = std::max(e_hi, d.restitution);
      deepest_here = std::max(deepest_here, d.penetration);
      EXPECT_LE(d.penetration, 0.001) << speed << " m/s, phase " << phase;
      EXPECT_NEAR(d.restitution, configured, 0.1 * configured) << speed << " m/s, phase " << phase;
    }
  std::printf("drops at 2-8 m/s: restitution %.4f-%.4f (configured %.4f), deepest %.2f mm\n", e_lo, e_hi,
              configured, 1e3 * deepest_here);
  // Bullet's own settings, as catchsim had them: the measurement sees the difference.
  WorldParams bullet = params;
  bullet.contact = ContactParams::bullet_defaults(params.dt);
  double deepest = 0.0;
  for (const double phase : {0.0, 0.3, 0.55, 0.8})
    deepest = std::max(deepest, drop_into_cup(8.0, phase, c, bullet).penetration);
  std::printf("with Bullet's settings at 8 m/s: deepest %.2f mm\n", 1e3 * deepest);
  EXPECT_GT(deepest, 0.004);
}

TEST(World, SubstepsAreChosenNearTheRobotOnly) {
  const RobotModel& m = testing::robot();
  TrialConfig c;
  testing::use_ball_and_cup(c);
  const RobotDescription d = testing::robot_with_cup(c);
  WorldParams params = c.world;
  World world(d, m, params);
  world.set_ball_state(Eigen::Vector3d(3.0, 3.0, 1.5), Eigen::Vector3d(-6.0, 0.0, 0.0));
  world.step();
  EXPECT_EQ(world.last_substeps(), params.min_substeps()) << "in flight, far from the robot";
  const Eigen::Isometry3d X_WC = world.link_frame(d.link_index("cup"));
  const Eigen::Vector3d axis = X_WC.linear().col(2), across = X_WC.linear().col(0);
  const Eigen::Vector3d above_bottom = X_WC * Eigen::Vector3d(0, 0, 0.005) + axis * (params.ball.radius + 0.004);
  world.set_ball_state(above_bottom, -6.0 * axis);
  world.step();
  EXPECT_EQ(world.last_substeps(),
            std::min(std::ceil(6.0 * params.dt / params.contact.penetration_budget), double(params.max_substeps())))
      << "falling onto the cup bottom at 6 m/s: the budget a step, down to the finest step";
  world.set_robot_state(m.q_start, JointVector::Zero());
  world.set_ball_state(above_bottom, 6.0 * across);
  world.step();
  EXPECT_EQ(world.last_substeps(), params.min_substeps()) << "moving along the bottom, not onto it";
  params.contact.physics_dt = params.contact.finest_physics_dt = params.dt;
  EXPECT_NO_THROW(World(testing::robot_description(), m, params));
  params.contact.physics_dt = 3e-4;
  EXPECT_THROW(World(testing::robot_description(), m, params), InputError) << "0.3 ms does not divide 1 ms";
  params.contact.physics_dt = 5e-4;
  params.contact.finest_physics_dt = 1e-3;
  EXPECT_THROW(World(testing::robot_description(), m, params), InputError) << "finest coarser than physics_dt";
}

}  // namespace
}  // namespace catchsim

namespace catchsim {
namespace {

/// The lacrosse ball (145 g) dropped down the cup's axis at 6 m/s onto the lined cup of an arm
/// holding still: how far and how fast the ball pushes the cup back.
struct Push {
  double speed = 0.0;     ///< of the cup along its axis right after the impact, m/s
  double deepest = 0.0;   ///< its largest displacement along the axis, m
  double after_50ms = 0.0;
};

Push push_on_the_cup(double effort_scale, double tau) {
  const RobotModel& m = testing::robot();
  TrialConfig c;
  testing::use_ball_and_cup(c, "lacrosse");
  RobotDescription d = testing::robot_with_cup(c);
  for (JointDescription& j : d.joints) j.effort *= effort_scale;
  World world(d, m, c.world);
  JointVector taus = JointVector::Zero();
  taus.head<kArmDof>().setConstant(tau);
  world.set_motor_time_constants(taus);
  const int cup = d.link_index("cup");
  const Eigen::Isometry3d X_WC = world.link_frame(cup);
  const Eigen::Vector3d axis = X_WC.linear().col(2), bottom = X_WC * Eigen::Vector3d(0, 0, c.cup.shape.bottom);
  world.set_ball_state(bottom + axis * (c.world.ball.radius + 0.01), -6.0 * axis);
  Push p;
  bool hit = false;
  for (int k = 0; k < 60; ++k) {
    // PD holds the start pose, as a trial's references do before a plan.
    world.command_velocities(
        pd_velocity_command(m, PdGains{}, m.q_start, JointVector::Zero(), world.joint_positions(), world.joint_velocities()));
    world.step();
    const double along = -(world.link_frame(cup).translation() - X_WC.translation()).dot(axis);
    if (!hit && world.ball_contacts().robot) {
      hit = true;
      p.speed = -world.link_point_velocity(cup, world.link_frame(cup).translation()).dot(axis);
    }
    p.deepest = std::max(p.deepest, along);
    if (hit) p.after_50ms = along;
  }
  EXPECT_TRUE(hit);
  return p;
}

// The ball's impulse reaches the joints through their motors, each bounded by the UR10's joint
// torque (links.json): the arm gives way at impact, and PD on the joints takes the cup back. Drives
// a thousand times stronger barely give; a velocity loop with a 30 ms lag gives way further.
TEST(World, TheArmYieldsToTheBallWithinItsTorqueLimits) {
  const Push ur10 = push_on_the_cup(1.0, 0.0), stiff = push_on_the_cup(1000.0, 0.0), lagging = push_on_the_cup(1.0, 0.03);
  std::printf("cup pushed back: UR10 torques %.3f m/s, %.2f mm deepest; 1000x torques %.3f m/s, %.2f mm; 30 ms "
              "velocity loop %.3f m/s, %.2f mm (%.2f mm after 50 ms)\n",
              ur10.speed, 1e3 * ur10.deepest, stiff.speed, 1e3 * stiff.deepest, lagging.speed, 1e3 * lagging.deepest,
              1e3 * lagging.after_50ms);
  EXPECT_GT(ur10.speed, 0.05) << "the arm gives way";
  EXPECT_LT(stiff.speed, 0.2 * ur10.speed) << "much stronger drives hold the cup";
  EXPECT_GT(lagging.deepest, 1.5 * ur10.deepest) << "a slower loop lets it go further";
  EXPECT_LT(ur10.after_50ms, 0.5 * ur10.deepest) << "the servos take it back";
}

}  // namespace
}  // namespace catchsim

namespace catchsim {
namespace {

// The ball dropped down the axis of the bottle's bottom half onto its base (PET, the tennis
// ball's pair) rebounds at the pair's restitution at each speed, at the default physics step and
// 2x and 4x finer: the contact with a multibody link reproduces Newton's law as the floor's does.
TEST(World, TheBallDroppedIntoTheBottleReboundsAtItsPairAtEveryStep) {
  TrialConfig c;
  testing::use_ball_and_cup(c, "tennis", "bottle_bottom");
  for (const int refine : {1, 2, 4}) {
    WorldParams params = c.world;
    params.contact = c.world.contact.refined(refine);
    for (const double speed : {1.0, 2.0, 4.0, 6.0}) {
      const Drop d = drop_into_cup(speed, 0.3, c, params);
      const double expected = c.cup.surface.restitution_at(speed);
      std::printf("bottle base at %.0f m/s, %dx finer: restitution %.4f (the pair's %.4f), deepest %.3f mm\n", speed,
                  refine, d.restitution, expected, 1e3 * d.penetration);
      EXPECT_NEAR(d.restitution, expected, 0.02) << speed << " m/s, " << refine << "x finer";
      EXPECT_LE(d.penetration, 0.001);
    }
  }
}

}  // namespace
}  // namespace catchsim
