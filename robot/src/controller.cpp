#include "catchsim/robot/controller.hpp"

#include "catchsim/core/fields.hpp"

#include <algorithm>
#include <cmath>

namespace catchsim {

void PdGains::fields(fields::Archive& a) {
  a.number("kp_arm", kp_arm, fields::closed(0.0, 1e4));
  a.number("kd_arm", kd_arm, fields::closed(0.0, 1e4));
  a.number("kp_base", kp_base, fields::closed(0.0, 1e4));
  a.number("kd_base", kd_base, fields::closed(0.0, 1e4));
  a.boolean("predict", predict, fields::Need::Optional);
}

void PdGains::validate() const { fields::validate(fields::of(*this), "controller"); }

JointVector pd_velocity_command(const RobotModel& model, const PdGains& gains, const JointVector& q_ref,
                                const JointVector& qd_ref, const JointVector& q, const JointVector& qd) {
  JointVector cmd;
  for (int i = 0; i < kDof; ++i) {
    const bool arm = i < kArmDof;
    const double kp = arm ? gains.kp_arm : gains.kp_base;
    const double kd = arm ? gains.kd_arm : gains.kd_base;
    const double v = qd_ref[i] + kp * (q_ref[i] - q[i]) + kd * (qd_ref[i] - qd[i]);
    const double vmax = model.limits(i).qd_max;
    cmd[i] = std::clamp(v, -vmax, vmax);
  }
  return cmd;
}

JointVector PdController::command(const ControlInput& in) {
  if (!gains_.predict) return pd_velocity_command(model_, gains_, in.q_ref, in.qd_ref, in.q, in.qd);
  const ActuationForecast f = in.context->forecast();
  JointVector q_arm, qd_arm, q_base, qd_base;
  in.context->reference(in.t + f.arm_steps * in.dt, q_arm, qd_arm);
  in.context->reference(in.t + f.base_steps * in.dt, q_base, qd_base);
  q_arm.tail<kDof - kArmDof>() = q_base.tail<kDof - kArmDof>();
  qd_arm.tail<kDof - kArmDof>() = qd_base.tail<kDof - kArmDof>();
  return pd_velocity_command(model_, gains_, q_arm, qd_arm, in.q + f.displacement, f.velocity);
}

}  // namespace catchsim
