#pragma once
/// The fixed description of the mobile manipulator: geometry, limits and the catch-space model.
/// Loaded once from assets/robot/*.json and shared read-only by planners, controllers and engine.

#include "catchsim/robot/types.hpp"

#include <Eigen/Geometry>

#include <array>
#include <string>

namespace catchsim {

namespace fields {
class Archive;
}

/// UR10 Denavit-Hartenberg lengths in metres (standard DH, alpha = [pi/2, 0, 0, pi/2, -pi/2, 0]).
struct UrDh {
  double d1 = 0.1273;
  double a2 = -0.612;
  double a3 = -0.5723;
  double d4 = 0.163941;
  double d5 = 0.1157;
  double d6 = 0.0922;
};

enum class JointType { Revolute, Prismatic };

/// Limits of one joint in SI units (rad or m, and their derivatives).
struct JointLimits {
  double q_min = 0.0;
  double q_max = 0.0;
  double qd_max = 0.0;
  double qdd_max = 0.0;
};

struct JointInfo {
  std::string name;
  JointType type = JointType::Revolute;
  JointLimits limits;
};

/// Collision-free space of the end-effector origin (Eqn 7), in the arm frame A:
/// x^2 + y^2 <= radius^2 and 0 <= z <= height.
struct CatchSpace {
  double radius = 1.36;
  double height = 2.0;
};

struct RobotModel {
  std::string name;
  std::string source;  ///< file the model was loaded from, for messages
  std::string text;    ///< the JSON it was parsed from (empty for a model built in code)
  UrDh dh;
  std::array<JointInfo, kDof> joints;
  /// Arm frame A (the UR base_link) in the base frame B: translation and yaw about z.
  Eigen::Vector3d p_BA = Eigen::Vector3d::Zero();
  double yaw_BA = 0.0;
  /// Catch point along the tool axis (DH z6) measured from the flange, metres.
  double tool_offset = 0.0;
  /// The fixed sixth joint of the 5-D catch spec (the paper's q6 bar).
  double q6_fixed = 1.5707963267948966;
  CatchSpace catch_space;
  /// The robot's start (rest) configuration.
  JointVector q_start = JointVector::Zero();

  const JointLimits& limits(int i) const { return joints[static_cast<std::size_t>(i)].limits; }

  /// The file's fields (assets/robot/*.json): angles in degrees there, radians here.
  void fields(fields::Archive& a);
};

/// Loads and validates a robot description. Throws InputError naming the file, field and value.
RobotModel load_robot_model(const std::string& path);
/// The same from the file's text; `source` names it in errors.
RobotModel parse_robot_model(const std::string& text, const std::string& source);

/// Validates a model built in code; the same checks as load_robot_model.
void validate_robot_model(const RobotModel& model);

}  // namespace catchsim
