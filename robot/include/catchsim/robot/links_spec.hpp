#pragma once
/// assets/robot/links.json: the robot's physical data beyond its kinematic model (masses, effort
/// limits, shapes), from which catchsim_gen_assets writes the URDF and meshes. The cup on the
/// flange is not the robot's: assets/cups/ describe it. Metres, kilograms, N and N m.

#include "catchsim/robot/robot_model.hpp"

#include <array>
#include <string>
#include <vector>

namespace catchsim {

struct Housing {
  bool present = false;  ///< drawn around the next joint's axis at the link's far end
  double radius = 0.0;
  double length = 0.0;
};

/// The child link of one arm joint.
struct ArmLinkSpec {
  double mass = 0.0;
  double effort = 0.0;  ///< the joint's effort limit
  /// The joint's working range on the hardware, radians: the URDF's hard stops. The planner's
  /// limits (ur10_ridgeback.json, Table II) lie within it.
  std::array<double, 2> range{0.0, 0.0};
  double radius = 0.0;  ///< of the link's cylinder
  Housing housing;
};

struct LinksSpec {
  std::string comment;
  int mesh_segments = 24;
  double inertia_radius = 0.075;
  double carriage_mass = 1.0;
  double base_mass = 195.0;
  Eigen::Vector3d chassis_size = Eigen::Vector3d::Zero();
  double wheel_radius = 0.0;
  double wheel_width = 0.0;
  std::vector<std::array<double, 2>> wheel_xy;
  double base_effort = 0.0;
  double arm_base_mass = 0.0;
  double arm_base_radius = 0.0;
  double arm_base_height = 0.0;
  /// Keyed in the file by the arm joints' names (the robot model's).
  std::array<std::string, kArmDof> arm_joint_names;
  std::array<ArmLinkSpec, kArmDof> arm;
  void fields(fields::Archive& a);
};

/// Reads links.json for `model` (its arm joints name the arm entries) and checks it against the
/// model: InputError naming the file, field and value.
LinksSpec load_links_spec(const std::string& path, const RobotModel& model);

}  // namespace catchsim
