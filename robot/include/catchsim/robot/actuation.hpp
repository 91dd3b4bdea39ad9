#pragma once
/// How a velocity command reaches the joints on the real robot. The robot's interface samples
/// the controller's command at its own rate and holds it (zero-order hold); the command takes
/// effect a number of interface cycles later; the robot limits the commanded velocity and how
/// fast it may change (URScript speedj's acceleration argument); and each joint's velocity loop
/// follows with a first-order lag. Every parameter zero is the ideal actuator: each command reaches the
/// motors at once. PD (controller.hpp) stays the reference tracker in front of this.

#include "catchsim/core/fields.hpp"
#include "catchsim/robot/robot_model.hpp"

#include <vector>

namespace catchsim {

/// One joint group's actuation (the arm's six joints, or the base's two).
struct ActuatorParams {
  double rate_hz = 0.0;           ///< interface rate; 0: every control step
  int dead_cycles = 0;            ///< interface cycles from a command to its effect
  double time_constant = 0.0;     ///< of the velocity response, s; 0: immediate
  double acceleration_cap = 0.0;  ///< per joint, rad/s^2 (m/s^2 for the base); 0: none
  double velocity_cap = 0.0;      ///< per joint, rad/s (m/s for the base): what the drive allows; 0: none
  /// A new command is approached at each joint's own acceleration limit (the robot model's, the
  /// planner's), as a controller does that passes its planned limits as speedj's acceleration;
  /// with acceleration_cap as well, the lower of the two.
  bool ramp_at_joint_limits = false;
  /// The group's joints reach a new command together, as speedj's leading axis sets the pace:
  /// each ramps at the share of its cap that makes it arrive with the slowest.
  bool synchronised = false;
  /// The velocity loop's lag acts in the joint's motor on its measured velocity, so that an
  /// impulse from outside (the ball's) is recovered over the time constant within the drive's
  /// torque limit, as a velocity-controlled joint does. False: the lag shapes the command alone
  /// and the motor holds it exactly (recordings made before it was a setting).
  bool lag_in_motor = true;

  void fields(fields::Archive& a);
  /// The control steps of dt in one interface cycle; InputError naming `where` when the rate does
  /// not divide the control rate into whole steps.
  int steps_per_cycle(double dt, const std::string& where) const;
};

struct ActuationParams {
  ActuatorParams arm, base;
  void fields(fields::Archive& a);
  /// Checks both groups against the control step dt.
  void validate(double dt) const;
};

/// What the joints will do before a command computed now takes effect, if they follow their
/// motors exactly: the state that command meets. A controller that closes its loop on it instead
/// of on the measured state (a Smith predictor) does not ring through the dead time.
struct ActuationForecast {
  int arm_steps = 0, base_steps = 0;  ///< control steps until then (0: the command acts at once)
  JointVector displacement = JointVector::Zero();  ///< of each joint until then
  JointVector velocity = JointVector::Zero();      ///< of each joint's motor then
};

/// The actuation's state over a trial, stepped once per control step; it starts at rest.
class Actuation {
 public:
  /// `model` gives each joint's acceleration limit, for ramp_at_joint_limits.
  Actuation(const ActuationParams& params, double dt, const RobotModel& model);
  /// The velocities the motors get at control step `step` (0, 1, ...) for the PD command `cmd`.
  JointVector apply(long step, const JointVector& cmd);
  /// The forecast for a command computed at `step`, before apply(step); velocity holds `qd` for a
  /// group whose command acts at once.
  ActuationForecast forecast(long step, const JointVector& qd) const;
  /// Each joint's velocity-loop time constant where its motor runs the lag (lag_in_motor), s; 0
  /// where the motor holds its command exactly.
  JointVector motor_time_constants() const;

 private:
  struct Group {
    ActuatorParams p;
    int first = 0, count = 0;
    int cycle_steps = 1;
    double alpha = 1.0;                  ///< lag per control step, 1 - exp(-dt / tau)
    std::vector<JointVector> in_flight;  ///< commands sampled, oldest first: dead_cycles + 1
    JointVector cap;                     ///< each joint's acceleration cap; 0: none
    JointVector slope;                   ///< each joint's ramp rate toward the held command
    JointVector held, limited, out;
    /// Control steps from `step` until a command computed then takes effect.
    int delay(long step) const;
  };
  void apply(Group& g, long step, const JointVector& cmd, JointVector& to_motors) const;
  /// What each joint's velocity does if it follows the lag model (the commands' response).
  JointVector lagged() const;

  double dt_;
  Group arm_, base_;
  mutable Group ahead_;  ///< forecast()'s scratch: a group run ahead
};

}  // namespace catchsim
