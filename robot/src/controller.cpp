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

}  // namespace catchsim
