#pragma once
/// The paper's trapezoidal velocity ramp (Eqn 5): from (q0, v0) accelerate at +-qdd_max to a cruise
/// velocity v_f, then cruise, so that q(t_f) = q_f exactly. After the catch a stopping ramp
/// decelerates at qdd_max to rest. Beyond the paper, a matched ramp ends at a chosen velocity
/// (accelerate, cruise, match), and soft hands stop every joint together, along the cup's path.

#include "catchsim/robot/robot_model.hpp"

#include <array>
#include <cmath>
#include <limits>

namespace catchsim {

enum class RampStatus {
  Ok,
  NoRealSolution,  ///< q_f cannot be reached at t_f with this acceleration (Eqn 5 has no real root)
  CruiseTooFast,   ///< the cruise velocity would exceed qd_max
  InvalidInput,    ///< non-finite value or t_f <= 0
};

const char* to_string(RampStatus status);

/// One joint's ramp. The root of Eqn 5 is chosen so that 0 <= t_a <= t_f always holds.
struct Ramp {
  double q0 = 0.0;
  double v0 = 0.0;
  double accel = 0.0;  ///< signed: +qdd_max, -qdd_max, or 0 when v_f = v0
  double t_accel = 0.0;
  double v_cruise = 0.0;
  double t_final = 0.0;
  /// A matched ramp's last phase: from t_match to t_final at accel_match, from v_cruise to the
  /// chosen final velocity. The paper's ramp has none (t_match infinite).
  double t_match = std::numeric_limits<double>::infinity();
  double accel_match = 0.0;

  double position(double t) const;
  double velocity(double t) const;
  double acceleration(double t) const;
  /// The velocity at t_final: the cruise's, or the matched one.
  double final_velocity() const { return t_match < t_final ? v_cruise + accel_match * (t_final - t_match) : v_cruise; }
};

struct RampResult {
  RampStatus status = RampStatus::InvalidInput;
  Ramp ramp;
};

/// Solves Eqn 5 for one joint.
RampResult plan_ramp(double q0, double v0, double q_f, double t_f, const JointLimits& limits);

/// The interval of q_f that plan_ramp accepts for (q0, v0, t_f) (empty when lo > hi): the ramp's
/// displacement grows monotonically with v_f, so Eqn 6's velocity bound maps to these end points.
struct ReachInterval {
  double lo = 0.0;
  double hi = -1.0;
  double v_lo = 0.0;  ///< cruise velocity at lo (d lo / d t_f); v_lo > v_hi when empty
  double v_hi = 0.0;  ///< cruise velocity at hi (d hi / d t_f)
  bool contains(double q) const { return q >= lo && q <= hi; }
};

ReachInterval reach_interval(double q0, double v0, double t_f, const JointLimits& limits);

/// The interval of q_f that a matched ramp reaches at t_f arriving at v_f: accelerate from v0 to a
/// cruise velocity c, cruise, then change to v_f, each change at qdd_max. Its displacement
///   D(c) = c t_f - s(c - v0) / (2 a) + s(v_f - c) / (2 a),  s(x) = x |x|,
/// grows with c (dD/dc is the cruise's duration), so the end points are D at the feasible cruise
/// velocities' ends: |c - v0| + |v_f - c| <= a t_f and |c| <= qd_max. Empty when |v_f| > qd_max
/// or |v_f - v0| > a t_f. Contained in reach_interval's (which leaves the final velocity free).
ReachInterval matched_reach_interval(double q0, double v0, double v_f, double t_f, const JointLimits& limits);

/// True when no matched ramp can arrive at v_f by t_f from v0 (|v_f| > qd_max or |v_f - v0| >
/// qdd_max t_f), whatever q_f: matched_reach_interval is then empty. Inline, as a cheap first test.
inline bool matched_velocity_capped(double v0, double v_f, double t_f, const JointLimits& limits) {
  return std::abs(v_f) > limits.qd_max || std::abs(v_f - v0) > limits.qdd_max * t_f;
}

/// A matched ramp that arrives at q_f with velocity v_f at t_f (q_f within
/// matched_reach_interval, up to rounding).
RampResult plan_matched_ramp(double q0, double v0, double q_f, double v_f, double t_f, const JointLimits& limits);

/// Deceleration from (q, v) to rest at qdd_max.
struct StopRamp {
  double q0 = 0.0;
  double v0 = 0.0;
  double decel = 0.0;  ///< signed, opposite to v0
  double t_stop = 0.0;

  double position(double t) const;
  double velocity(double t) const;
  double acceleration(double t) const;
  double final_position() const { return position(t_stop); }
};

StopRamp plan_stop(double q, double v, const JointLimits& limits);

/// Soft hands: every joint decelerates from (q, qd) to rest in one common time T, so the joint
/// velocity keeps its direction and the cup keeps to the ball's path as it slows. The shortest T
/// within Table II is T_min = max_i |qd_i| / qdd_max_i; `softness` in (0, 1] stretches it to
/// T_min / softness, shortened (not below T_min) where a joint would otherwise pass its position
/// limit: the deceleration uses the reach left.
std::array<StopRamp, kDof> plan_soft_stop(const RobotModel& model, const JointVector& q, const JointVector& qd,
                                          double softness);

/// The stops from (q, qd): soft hands (plan_soft_stop) with softness > 0, else each joint's plan_stop.
std::array<StopRamp, kDof> plan_stops(const RobotModel& model, const JointVector& q, const JointVector& qd,
                                      double softness);
/// True when every stop ends within its joint's position limits.
bool stops_within_limits(const RobotModel& model, const std::array<StopRamp, kDof>& stops);

/// All eight joints: the catch ramps until t_f, then the stopping ramps.
struct CatchTrajectory {
  std::array<Ramp, kDof> ramps;
  std::array<StopRamp, kDof> stops;
  double t_final = 0.0;
  double softness = 0.0;  ///< 0: the paper's stops, each joint at its qdd_max; else plan_soft_stop's

  /// Desired position, velocity and acceleration at time t since the trajectory started.
  void sample(double t, JointVector& q, JointVector& qd, JointVector& qdd) const;
  /// True when every stopping ramp ends within the joint position limits.
  bool stops_within_limits(const RobotModel& model) const;
  /// Ends the catch ramps at t (before t_final) and stops from the state there, as the stops
  /// would from t_final: soft hands once the ball is in the cup earlier than planned.
  void stop_at(double t, const RobotModel& model);
};

struct CatchTrajectoryResult {
  RampStatus status = RampStatus::InvalidInput;
  int failed_joint = -1;
  CatchTrajectory trajectory;
};

/// The catch ramps to (q_f, t_f), then the stops. With qd_f the ramps are matched, arriving at
/// those velocities; without, they are Eqn 5's. softness > 0 stops with soft hands.
CatchTrajectoryResult plan_catch_trajectory(const RobotModel& model, const JointVector& q0,
                                            const JointVector& qd0, const JointVector& q_f,
                                            double t_f, const JointVector* qd_f = nullptr,
                                            double softness = 0.0);

}  // namespace catchsim
