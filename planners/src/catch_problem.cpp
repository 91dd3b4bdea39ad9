#include "catchsim/planners/catch_problem.hpp"

#include "catchsim/core/fields.hpp"
#include "catchsim/robot/kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace catchsim {
namespace {

void require_finite(const Eigen::Vector3d& v, const char* what) {
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(v[i]))
      throw InputError(std::string("catch problem: ") + what + "[" + std::to_string(i) +
                       "] must be finite, got " + format_value(v[i]));
}

}  // namespace

void validate_problem(const CatchProblem& p) {
  require_finite(p.ball.a0, "ball.a0");
  require_finite(p.ball.a1, "ball.a1");
  require_finite(p.ball.a2, "ball.a2");
  for (int i = 0; i < kDof; ++i) {
    if (!std::isfinite(p.q0[i]))
      throw InputError("catch problem: q0[" + std::to_string(i) + "] must be finite, got " +
                       format_value(p.q0[i]));
    if (!std::isfinite(p.qd0[i]))
      throw InputError("catch problem: qd0[" + std::to_string(i) + "] must be finite, got " +
                       format_value(p.qd0[i]));
  }
  if (!std::isfinite(p.weights.arm) || p.weights.arm < 0.0)
    throw InputError("catch problem: weights.arm must be finite and >= 0, got " +
                     format_value(p.weights.arm));
  if (!std::isfinite(p.weights.base) || p.weights.base < 0.0)
    throw InputError("catch problem: weights.base must be finite and >= 0, got " +
                     format_value(p.weights.base));
  if (!std::isfinite(p.floor_z))
    throw InputError("catch problem: floor_z must be finite, got " + format_value(p.floor_z));
  if (!(p.impact_speed_max > 0.0))
    throw InputError("catch problem: impact_speed_max must be > 0 (or infinite), got " +
                     format_value(p.impact_speed_max));
}

void CatchMatching::fields(fields::Archive& a) {
  a.number("match", share, fields::closed(0.0, 1.0));
  a.integer("match_steps", steps, 1, 20);
  a.number("impact_weight", weight, fields::non_negative());
  a.boolean("impact_bound", bound);
  a.number("soft", softness, fields::closed(0.0, 1.0));
}

namespace {

/// cup_velocity_to_joints at a configuration whose approach axis is n and Jacobian J.
JointVector cup_velocity_from_jacobian(const RobotModel& model, const EndEffectorJacobian& J, const Eigen::Vector3d& n,
                                       const Eigen::Vector3d& v_W) {
  // Rows: the catch point's velocity, then the approach axis's rate along two directions normal to
  // it (the rate along n is 0 for any motion, n staying a unit vector): 5 independent rows. Each
  // column scaled by its joint's qd_max; the least-norm solve is u = D A^T (A D^2 A^T)^-1 y.
  const Eigen::Vector3d e1 = n.unitOrthogonal(), e2 = n.cross(e1);
  double a[kArmDof][5];
  for (int k = 0; k < kArmDof; ++k) {
    const double s = model.limits(k).qd_max;
    for (int r = 0; r < 3; ++r) a[k][r] = s * J.J_p(r, k);
    a[k][3] = s * e1.dot(J.J_n.col(k));
    a[k][4] = s * e2.dot(J.J_n.col(k));
  }
  // By hand, the lower triangle only, at 5 x 5: Eigen's LLT and product cost three times as much.
  // The base's columns move the catch point along x or y alone, so they add to G(0,0) and G(1,1).
  const double sx = model.limits(kBaseX).qd_max, sy = model.limits(kBaseY).qd_max;
  double L[5][5];
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j <= i; ++j) {
      double g = 0.0;
      for (int k = 0; k < kArmDof; ++k) g += a[k][i] * a[k][j];
      L[i][j] = g;
    }
  L[0][0] += sx * sx;
  L[1][1] += sy * sy;
  // A relative ridge, so that a singular configuration still solves (its velocities then refuse
  // every share but 0); a regular one it leaves to rounding.
  const double ridge = 1e-12 * (L[0][0] + L[1][1] + L[2][2] + L[3][3] + L[4][4]);
  for (int i = 0; i < 5; ++i) L[i][i] += ridge;
  for (int j = 0; j < 5; ++j) {
    double d = L[j][j];
    for (int k = 0; k < j; ++k) d -= L[j][k] * L[j][k];
    if (!(d > 0.0)) return JointVector::Constant(std::numeric_limits<double>::quiet_NaN());  // refused by every share
    L[j][j] = std::sqrt(d);
    for (int i = j + 1; i < 5; ++i) {
      double x = L[i][j];
      for (int k = 0; k < j; ++k) x -= L[i][k] * L[j][k];
      L[i][j] = x / L[j][j];
    }
  }
  double w[5] = {v_W.x(), v_W.y(), v_W.z(), 0.0, 0.0};
  for (int i = 0; i < 5; ++i) {
    for (int k = 0; k < i; ++k) w[i] -= L[i][k] * w[k];
    w[i] /= L[i][i];
  }
  for (int i = 4; i >= 0; --i) {
    for (int k = i + 1; k < 5; ++k) w[i] -= L[k][i] * w[k];
    w[i] /= L[i][i];
  }
  JointVector u;
  for (int k = 0; k < kArmDof; ++k) {
    double x = 0.0;
    for (int r = 0; r < 5; ++r) x += a[k][r] * w[r];
    u[k] = model.limits(k).qd_max * x;
  }
  u[kBaseX] = sx * sx * w[0];
  u[kBaseY] = sy * sy * w[1];
  return u;
}

}  // namespace

JointVector cup_velocity_to_joints(const RobotModel& model, const JointVector& q, const Eigen::Vector3d& v_W) {
  EndEffectorJacobian J;
  const EndEffector ee = forward_kinematics(model, q, &J);
  return cup_velocity_from_jacobian(model, J, ee.n_W, v_W);
}

MatchedCatch match_catch(const RobotModel& model, const CatchProblem& problem, const JointVector& q_f, double t_f,
                         const CatchMatching& matching) {
  EndEffectorJacobian J;
  const EndEffector ee = forward_kinematics(model, q_f, &J);
  return match_catch(model, problem, q_f, t_f, matching, ee, J, std::numeric_limits<double>::infinity());
}

MatchedCatch match_catch(const RobotModel& model, const CatchProblem& problem, const JointVector& q_f, double t_f,
                         const CatchMatching& matching, const EndEffector& ee, const EndEffectorJacobian& J,
                         double cost_above) {
  MatchedCatch out;
  const Eigen::Vector3d b_v = problem.ball.velocity(t_f);
  const JointVector unit = cup_velocity_from_jacobian(model, J, ee.n_W, b_v);
  const Eigen::Vector3d v_unit = J.J_p * unit;
  int failed = 0;  // the joint that refused the last share, tried first at the next (lower) one
  for (int k = matching.steps; k >= 0; --k) {
    const double share = matching.share * static_cast<double>(k) / static_cast<double>(matching.steps);
    const double speed = (b_v - share * v_unit).norm();
    if (matching.bound && speed > problem.impact_speed_max) return out;  // lower shares only go faster
    if (matching.weight * speed * speed > cost_above) {
      out.beaten = true;  // and so is every lower share's
      return out;
    }
    // Every joint's velocity cap first, then their reaches: most shares fail a cap (84 % of the
    // refusals on Table I throws), which costs no ramp.
    bool feasible = true;
    for (int pass = 0; pass < 2 && feasible; ++pass)
      for (int n = 0; n < kDof && feasible; ++n) {
        const int i = n == 0 ? failed : (n <= failed ? n - 1 : n);
        const JointLimits& lim = model.limits(i);
        const double v_f = share * unit[i];
        feasible = pass == 0 ? !matched_velocity_capped(problem.qd0[i], v_f, t_f, lim)
                             : matched_reach_interval(problem.q0[i], problem.qd0[i], v_f, t_f, lim).contains(q_f[i]);
        if (!feasible) failed = i;
      }
    // The cup stops after the catch: from the matched velocity, past a position limit is a crash.
    if (!feasible || !stops_within_limits(model, plan_stops(model, q_f, share * unit, matching.softness))) continue;
    out.ok = true;
    out.share = share;
    out.impact_speed = speed;
    out.cost = matching.weight * speed * speed;
    out.qd_f = share * unit;
    return out;
  }
  return out;
}

double retention_speed(double depth, double restitution) {
  return std::sqrt(2.0 * kGravity * depth) / restitution;
}

double catch_cost(const CatchProblem& problem, const JointVector& q_f) {
  const JointVector d = q_f - problem.q0;
  return problem.weights.arm * d.head<kArmDof>().squaredNorm() +
         problem.weights.base * d.tail<2>().squaredNorm();
}

double catch_horizon(const CatchProblem& problem, double t_cap) {
  return std::min(t_cap, problem.ball.time_to_height(problem.floor_z));
}

const char* to_string(Violation v) {
  switch (v) {
    case Violation::None: return "none";
    case Violation::Time: return "time";
    case Violation::PositionLimit: return "position_limit";
    case Violation::Ramp: return "ramp";
    case Violation::CatchSpace: return "catch_space";
  }
  return "unknown";
}

namespace {

/// Eqn 6's end-point limits and t_f's sign, before the catch point is computed.
Feasibility joint_feasibility(const RobotModel& model, const CatchProblem& problem, const JointVector& q_f, double t_f) {
  Feasibility f;
  if (!std::isfinite(t_f) || !(t_f > 0.0)) {
    f.violation = Violation::Time;
    return f;
  }
  for (int i = 0; i < kDof; ++i) {
    const JointLimits& lim = model.limits(i);
    if (!(q_f[i] >= lim.q_min && q_f[i] <= lim.q_max)) {
      f.violation = Violation::PositionLimit;
      f.joint = i;
      return f;
    }
    if (!reach_interval(problem.q0[i], problem.qd0[i], t_f, lim).contains(q_f[i])) {
      f.violation = Violation::Ramp;
      f.joint = i;
      return f;
    }
  }
  return f;
}

}  // namespace

Feasibility check_feasibility(const RobotModel& model, const CatchProblem& problem,
                              const JointVector& q_f, double t_f) {
  Feasibility f = joint_feasibility(model, problem, q_f, t_f);
  if (f.ok() && !in_catch_space(model, forward_kinematics(model, q_f).p_WE, q_f[kBaseX], q_f[kBaseY]))
    f.violation = Violation::CatchSpace;
  return f;
}

Feasibility check_feasibility(const RobotModel& model, const CatchProblem& problem, const JointVector& q_f,
                              double t_f, const EndEffector& ee) {
  Feasibility f = joint_feasibility(model, problem, q_f, t_f);
  if (f.ok() && !in_catch_space(model, ee.p_WE, q_f[kBaseX], q_f[kBaseY])) f.violation = Violation::CatchSpace;
  return f;
}

CatchVerification verify_catch(const RobotModel& model, const CatchProblem& problem,
                               const JointVector& q_f, double t_f, double position_tol,
                               double normal_tol, const JointVector* qd_f) {
  CatchVerification v;
  if (!q_f.allFinite() || !std::isfinite(t_f) || !(t_f > 0.0)) {
    v.failure = "non-finite configuration or t_f <= 0";
    return v;
  }
  const EndEffector ee = forward_kinematics(model, q_f);
  const Eigen::Vector3d b_p = problem.ball.position(t_f);
  const Eigen::Vector3d b_v = problem.ball.velocity(t_f);
  v.position_error = (ee.p_WE - b_p).norm();
  const double speed = b_v.norm();
  v.normal_error = speed > 0.0 ? std::acos(std::clamp(-ee.n_W.dot(b_v) / speed, -1.0, 1.0)) : kPi;
  if (!(v.position_error <= position_tol)) {
    v.failure = "catch point misses the ball by " + format_value(v.position_error) + " m";
    return v;
  }
  if (!(v.normal_error <= normal_tol)) {
    v.failure = "normal misses -b_v by " + format_value(v.normal_error) + " rad";
    return v;
  }
  const CatchTrajectoryResult traj = plan_catch_trajectory(model, problem.q0, problem.qd0, q_f, t_f, qd_f);
  if (traj.status != RampStatus::Ok) {
    v.failure = "joint " + model.joints[static_cast<std::size_t>(traj.failed_joint)].name +
                " trapezoid: " + to_string(traj.status);
    return v;
  }
  for (int i = 0; i < kDof; ++i) {
    const JointLimits& lim = model.limits(i);
    const Ramp& r = traj.trajectory.ramps[static_cast<std::size_t>(i)];
    if (q_f[i] < lim.q_min || q_f[i] > lim.q_max) {
      v.failure = "joint " + model.joints[static_cast<std::size_t>(i)].name + " position " +
                  format_value(q_f[i]) + " outside its limits";
      return v;
    }
    if (std::abs(r.v_cruise) > lim.qd_max * (1.0 + 1e-9) || std::abs(r.final_velocity()) > lim.qd_max * (1.0 + 1e-9) ||
        std::abs(r.accel) > lim.qdd_max * (1.0 + 1e-12) || std::abs(r.accel_match) > lim.qdd_max * (1.0 + 1e-12)) {
      v.failure = "joint " + model.joints[static_cast<std::size_t>(i)].name + " ramp exceeds its limits";
      return v;
    }
  }
  if (!in_catch_space(model, ee.p_WE, q_f[kBaseX], q_f[kBaseY])) {
    v.failure = "catch point outside the catch space (Eqn 7)";
    return v;
  }
  v.ok = true;
  return v;
}

}  // namespace catchsim
