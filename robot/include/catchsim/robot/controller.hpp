#pragma once
/// The controller between the planner's references and the actuation: an interface any controller
/// implements (a plug-in's too, registered by name in catchsim/planners/registry.hpp), and PD control
/// as on the real robot, the one built in: position error becomes a velocity command, which the
/// joints' own velocity controllers (in simulation, Bullet's joint motors) then track.

#include "catchsim/robot/actuation.hpp"
#include "catchsim/robot/robot_model.hpp"

#include <string>

namespace catchsim {

struct PdGains {
  double kp_arm = 20.0;   ///< 1/s
  double kd_arm = 0.05;   ///< dimensionless, on the velocity error
  double kp_base = 10.0;
  double kd_base = 0.05;
  /// Close the loop on the state the command will meet when it takes effect (the actuation's
  /// forecast, against the references then) instead of on the measured state: a Smith predictor
  /// for the interface's dead time.
  bool predict = false;

  void fields(fields::Archive& a);
  /// Throws InputError naming a gain that is negative or not finite.
  void validate() const;
};

/// qd_cmd = qd_ref + kp (q_ref - q) + kd (qd_ref - qd), limited to each joint's qd_max.
JointVector pd_velocity_command(const RobotModel& model, const PdGains& gains, const JointVector& q_ref,
                                const JointVector& qd_ref, const JointVector& q, const JointVector& qd);

/// What the trial offers a controller beyond this step's values, computed only when asked.
class ControlContext {
 public:
  /// The references at time t (s since release): the active plan's, the start pose held before it.
  virtual void reference(double t, JointVector& q, JointVector& qd) const = 0;
  /// When a command computed now takes effect, and the joints' motion until then (the actuation's
  /// dead time and lag; zero steps under ideal actuation).
  virtual ActuationForecast forecast() const = 0;

 protected:
  ~ControlContext() = default;
};

/// One control step's inputs: all in the world frame, SI units.
struct ControlInput {
  double t = 0.0;   ///< s since release
  double dt = 0.0;  ///< the control step, s
  JointVector q_ref = JointVector::Zero(), qd_ref = JointVector::Zero();  ///< the references now
  /// The joint state as the controller sees it (the base through odometry when configured).
  JointVector q = JointVector::Zero(), qd = JointVector::Zero();
  bool ball_estimated = false;  ///< whether the estimator has a ball yet
  double ball_t = 0.0;          ///< the estimate's time, s since release (behind t by the sensing's latency)
  Eigen::Vector3d ball_p = Eigen::Vector3d::Zero(), ball_v = Eigen::Vector3d::Zero();  ///< the estimate, m, m/s
  const ControlContext* context = nullptr;  ///< never null during a trial
};

/// A controller: velocity commands from the references and the state, once per control step, in
/// order. The commands (rad/s for the arm, m/s for the base) then go through the actuation model,
/// which limits and delays them as it does PD's.
/// Determinism: a trial is a pure function of its configuration, seed and index, so a controller
/// must be too: no wall clock, no global or unseeded random numbers, no state shared between the
/// controllers of different trials (a campaign runs trials on several threads at once).
class Controller {
 public:
  virtual ~Controller() = default;
  /// The name with its parameters, as a spec would give them ("pd", "mine:gain=2").
  virtual std::string name() const = 0;
  virtual JointVector command(const ControlInput& in) = 0;
};

/// The built-in controller: PD on the references now, or with gains.predict on the state and
/// references when the command takes effect (a Smith predictor for the interface's dead time).
class PdController final : public Controller {
 public:
  PdController(const RobotModel& model, const PdGains& gains) : model_(model), gains_(gains) {}
  std::string name() const override { return "pd"; }
  JointVector command(const ControlInput& in) override;

 private:
  const RobotModel& model_;
  PdGains gains_;
};

}  // namespace catchsim
