#pragma once
/// Analytic inverse kinematics of the UR10 for the paper's 5-D catch spec: a catch-point position,
/// an approach normal and the base position fix q1..q5; q6 is given (the paper's q6 bar).

#include "catchsim/robot/robot_model.hpp"

#include <Eigen/Core>

#include <array>

namespace catchsim {

enum class IkStatus {
  Ok,            ///< at least one solution within the joint position limits
  Unreachable,   ///< the wrist centre is out of the arm's reach
  Singular,      ///< every candidate is at the wrist singularity (sin q5 = 0): q234 undetermined
  OutOfLimits,   ///< solutions exist, but none has all angles within the position limits
  InvalidInput,  ///< non-finite input or a zero-length normal
};

const char* to_string(IkStatus status);

struct IkTarget {
  Eigen::Vector3d p_WE = Eigen::Vector3d::Zero();  ///< catch point in the world
  Eigen::Vector3d n_W = Eigen::Vector3d::UnitZ();  ///< approach normal in the world (any length > 0)
  double x_b = 0.0;                                ///< base position
  double y_b = 0.0;
};

struct IkSolutions {
  IkStatus status = IkStatus::InvalidInput;
  int count = 0;  ///< valid entries in q, up to 8
  std::array<ArmVector, 8> q;
};

/// Every arm solution for the target, angles wrapped into the joint limits, with q6 = q6.
IkSolutions solve_ik(const RobotModel& model, const IkTarget& target, double q6);

/// As above with q6 = model.q6_fixed.
IkSolutions solve_ik(const RobotModel& model, const IkTarget& target);

/// Shifts q by a multiple of 2*pi into [q_min, q_max]; false when no shift fits.
bool wrap_into_limits(double& q, const JointLimits& limits);

}  // namespace catchsim
