#include "catchsim/robot/links_spec.hpp"

#include "catchsim/core/fields.hpp"

namespace catchsim {

void LinksSpec::fields(fields::Archive& a) {
  using fields::positive;
  a.text("comment", comment, fields::Need::Optional);
  a.integer("mesh_segments", mesh_segments, 6, 128);
  a.number("inertia_cylinder_radius", inertia_radius, positive());
  a.nested("base", [&](fields::Archive& b) {
    b.number("carriage_mass", carriage_mass, positive());
    b.number("mass", base_mass, positive());
    b.numbers("chassis_size", chassis_size.data(), 3, positive());
    b.number("wheel_radius", wheel_radius, positive());
    b.number("wheel_width", wheel_width, positive());
    std::size_t wheels = wheel_xy.size();
    b.sequence("wheel_xy", wheels, 0, 8, [&](std::size_t i, fields::Archive& w) {
      if (wheel_xy.size() <= i) wheel_xy.resize(i + 1);
      w.numbers("", wheel_xy[i].data(), 2);
    });
    wheel_xy.resize(wheels);
    b.number("effort", base_effort, positive());
  });
  a.nested("arm_base", [&](fields::Archive& b) {
    b.number("mass", arm_base_mass, positive());
    b.number("radius", arm_base_radius, positive());
    b.number("height", arm_base_height, positive());
  });
  a.nested("arm", [&](fields::Archive& arm_fields) {
    for (std::size_t i = 0; i < arm.size(); ++i)
      arm_fields.nested(arm_joint_names[i], [&](fields::Archive& l) {
        ArmLinkSpec& link = arm[i];
        l.number("mass", link.mass, positive());
        l.number("effort", link.effort, positive());
        l.numbers("range_deg", link.range.data(), 2, fields::closed(-720.0, 720.0), fields::Need::Required,
                  kPi / 180.0);
        l.number("radius", link.radius, positive());
        l.nested("housing", [&](fields::Archive& h) {
          h.number("radius", link.housing.radius, positive());
          h.number("length", link.housing.length, positive());
        }, fields::Need::Optional, &link.housing.present);
      });
  });
}

LinksSpec load_links_spec(const std::string& path, const RobotModel& model) {
  LinksSpec s;
  for (int i = 0; i < kArmDof; ++i)
    s.arm_joint_names[static_cast<std::size_t>(i)] = model.joints[static_cast<std::size_t>(i)].name;
  fields::from_json(fields::read_file(path, "links description", 1u << 20), path, s);
  auto fail = [&](const std::string& field, const std::string& what) {
    throw InputError(path + ": " + field + ": " + what);
  };
  const double deck = model.p_BA.z();
  if (!(s.chassis_size.z() <= deck))
    fail("base.chassis_size[2]", "chassis height " + format_value(s.chassis_size.z()) +
                                     " exceeds the deck height arm_mount.xyz[2] = " + format_value(deck) + " in " +
                                     model.source);
  if (!(2.0 * s.wheel_radius <= deck))
    fail("base.wheel_radius",
         "wheel diameter " + format_value(2.0 * s.wheel_radius) + " exceeds the deck height " + format_value(deck));
  for (int i = 0; i < kArmDof; ++i) {
    const ArmLinkSpec& link = s.arm[static_cast<std::size_t>(i)];
    const JointLimits& planned = model.limits(i);
    if (!(link.range[0] <= planned.q_min && planned.q_max <= link.range[1]))
      fail("arm." + s.arm_joint_names[static_cast<std::size_t>(i)] + ".range_deg",
           "the hardware's range must hold the planner's limits [" + format_value(planned.q_min) + ", " +
               format_value(planned.q_max) + "] rad of " + model.source);
  }
  if (s.arm.back().housing.present)
    fail("arm." + s.arm_joint_names.back() + ".housing", "the last link has no next joint to house");
  return s;
}

}  // namespace catchsim
