#include "catchsim/robot/robot_model.hpp"

#include "catchsim/core/fields.hpp"

#include <cmath>

namespace catchsim {
namespace {

constexpr double kDegToRad = kPi / 180.0;

void joint_fields(fields::Archive& a, JointInfo& j) {
  a.text("name", j.name);
  a.enumeration("type", j.type, {{"revolute", JointType::Revolute}, {"prismatic", JointType::Prismatic}});
  // Revolute limits are given in degrees (q_min_deg, ...), prismatic ones in metres (q_min, ...).
  const bool revolute = j.type == JointType::Revolute;
  const std::string unit = revolute ? "_deg" : "";
  const double scale = revolute ? kDegToRad : 1.0;
  a.number("q_min" + unit, j.limits.q_min, fields::finite(), fields::Need::Required, scale);
  a.number("q_max" + unit, j.limits.q_max, fields::finite(), fields::Need::Required, scale);
  a.number("qd_max" + unit, j.limits.qd_max, fields::positive(), fields::Need::Required, scale);
  a.number("qdd_max" + unit, j.limits.qdd_max, fields::positive(), fields::Need::Required, scale);
}

}  // namespace

void RobotModel::fields(fields::Archive& a) {
  using fields::Need;
  a.text("name", name);
  a.nested("ur10_dh", [&](fields::Archive& d) {
    d.number("d1", dh.d1);
    d.number("a2", dh.a2);
    d.number("a3", dh.a3);
    d.number("d4", dh.d4, fields::positive());
    d.number("d5", dh.d5);
    d.number("d6", dh.d6);
  });
  a.nested("arm_mount", [&](fields::Archive& m) {
    m.vector3("xyz", p_BA);
    m.number("yaw_deg", yaw_BA, fields::finite(), Need::Required, kDegToRad);
  });
  a.number("tool_offset", tool_offset, fields::non_negative());
  a.number("q6_fixed_deg", q6_fixed, fields::finite(), Need::Required, kDegToRad);
  a.nested("catch_space", [&](fields::Archive& c) {
    c.number("radius", catch_space.radius, fields::positive());
    c.number("height", catch_space.height, fields::positive());
  });
  std::size_t n = joints.size();
  a.sequence("joints", n, joints.size(), joints.size(),
             [&](std::size_t i, fields::Archive& j) { joint_fields(j, joints[i]); });
  a.nested("start", [&](fields::Archive& s) {
    s.numbers("arm_deg", q_start.data(), kArmDof, fields::finite(), Need::Required, kDegToRad);
    s.numbers("base", q_start.data() + kArmDof, 2);
  });
}

void validate_robot_model(const RobotModel& m) {
  const std::string file = m.source.empty() ? std::string("<robot model>") : m.source;
  fields::validate(fields::of(m), file);
  auto fail = [&](const std::string& field, const std::string& what) {
    throw InputError(file + ": " + field + ": " + what);
  };
  if (m.dh.a2 == 0.0) fail("ur10_dh.a2", "must be non-zero, got 0");
  if (m.dh.a3 == 0.0) fail("ur10_dh.a3", "must be non-zero, got 0");
  for (int i = 0; i < kDof; ++i) {
    const JointInfo& j = m.joints[static_cast<std::size_t>(i)];
    const std::string p = "joints[" + std::to_string(i) + "]";
    const JointType expected = i < kArmDof ? JointType::Revolute : JointType::Prismatic;
    if (j.type != expected)
      fail(p + ".type", std::string("joint ") + std::to_string(i) + " must be " +
                            (i < kArmDof ? "revolute (UR10 joints come first)"
                                         : "prismatic (base x, then base y)"));
    if (!(j.limits.q_min < j.limits.q_max))
      fail(p, "q_min must be < q_max, got " + format_value(j.limits.q_min) + " >= " +
                  format_value(j.limits.q_max));
    const double q = m.q_start[i];
    if (q < j.limits.q_min || q > j.limits.q_max)
      fail("start", "joint " + j.name + " start " + format_value(q) + " is outside [" +
                        format_value(j.limits.q_min) + ", " + format_value(j.limits.q_max) + "]");
  }
  const JointLimits& l6 = m.limits(5);
  if (m.q6_fixed < l6.q_min || m.q6_fixed > l6.q_max)
    fail("q6_fixed_deg", "must lie within joint 6's limits, got " + format_value(m.q6_fixed) + " rad");
}

RobotModel load_robot_model(const std::string& path) {
  return parse_robot_model(fields::read_file(path, "robot description", 1u << 20), path);
}

RobotModel parse_robot_model(const std::string& text, const std::string& path) {
  RobotModel m;
  fields::from_json(text, path, m);
  m.source = path;
  m.text = text;
  validate_robot_model(m);
  return m;
}

}  // namespace catchsim
