#pragma once
/// Forward kinematics of the 8-DOF system. Frames: W world, B base (at (x_b, y_b, 0), yaw fixed),
/// A arm (UR base_link), D0..D6 the UR10 DH frames (D0 = A turned by pi about z), E the catch point
/// on the tool axis. The approach normal n is the D6 z axis.

#include "catchsim/robot/robot_model.hpp"

#include <Eigen/Geometry>

#include <array>

namespace catchsim {

struct EndEffector {
  Eigen::Vector3d p_WE = Eigen::Vector3d::Zero();  ///< catch point in the world
  Eigen::Vector3d n_W = Eigen::Vector3d::UnitZ();  ///< approach normal (tool axis) in the world
};

/// Partial derivatives of p_WE and n_W with respect to the 8 joints.
struct EndEffectorJacobian {
  Eigen::Matrix<double, 3, kDof> J_p = Eigen::Matrix<double, 3, kDof>::Zero();
  Eigen::Matrix<double, 3, kDof> J_n = Eigen::Matrix<double, 3, kDof>::Zero();
};

/// Pose of DH frame 0 in the world for a base position: X_WD0.
Eigen::Isometry3d dh0_in_world(const RobotModel& model, double x_b, double y_b);

/// Pose of the arm frame A in the world: X_WA.
Eigen::Isometry3d arm_in_world(const RobotModel& model, double x_b, double y_b);

/// The arm joints' sines and cosines: what the kinematics needs of their angles.
struct ArmSinCos {
  ArmVector sin, cos;
};

/// World poses of DH frames 0..6 (6 is the tool flange).
std::array<Eigen::Isometry3d, 7> dh_frames_in_world(const RobotModel& model, const JointVector& q);
/// The same from the base's position and the arm joints' sines and cosines (an IK has them).
std::array<Eigen::Isometry3d, 7> dh_frames_in_world(const RobotModel& model, double x_b, double y_b,
                                                    const ArmSinCos& arm);

/// Catch point and approach normal; fills the Jacobian when J is not null.
EndEffector forward_kinematics(const RobotModel& model, const JointVector& q,
                               EndEffectorJacobian* J = nullptr);
/// The same from the base's position and the arm joints' sines and cosines.
EndEffector forward_kinematics(const RobotModel& model, double x_b, double y_b, const ArmSinCos& arm,
                               EndEffectorJacobian* J = nullptr);

/// The catch point expressed in the arm frame A, as Eqn 7 needs it.
Eigen::Vector3d catch_point_in_arm(const RobotModel& model, const Eigen::Vector3d& p_WE, double x_b,
                                   double y_b);

/// Eqn 7: is a world point inside the collision-free semi-cylinder for this base position?
bool in_catch_space(const RobotModel& model, const Eigen::Vector3d& p_WE, double x_b, double y_b);

}  // namespace catchsim
