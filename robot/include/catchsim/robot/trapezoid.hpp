#pragma once
/// The paper's trapezoidal velocity ramp (Eqn 5): from (q0, v0) accelerate at +-qdd_max to a cruise
/// velocity v_f, then cruise, so that q(t_f) = q_f exactly. After the catch a stopping ramp
/// decelerates at qdd_max to rest.

#include "catchsim/robot/robot_model.hpp"

#include <array>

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

  double position(double t) const;
  double velocity(double t) const;
  double acceleration(double t) const;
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

/// All eight joints: the catch ramps until t_f, then the stopping ramps.
struct CatchTrajectory {
  std::array<Ramp, kDof> ramps;
  std::array<StopRamp, kDof> stops;
  double t_final = 0.0;

  /// Desired position, velocity and acceleration at time t since the trajectory started.
  void sample(double t, JointVector& q, JointVector& qd, JointVector& qdd) const;
  /// True when every stopping ramp ends within the joint position limits.
  bool stops_within_limits(const RobotModel& model) const;
};

struct CatchTrajectoryResult {
  RampStatus status = RampStatus::InvalidInput;
  int failed_joint = -1;
  CatchTrajectory trajectory;
};

CatchTrajectoryResult plan_catch_trajectory(const RobotModel& model, const JointVector& q0,
                                            const JointVector& qd0, const JointVector& q_f,
                                            double t_f);

}  // namespace catchsim
