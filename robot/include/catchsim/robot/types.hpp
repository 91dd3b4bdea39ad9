#pragma once
/// Joint-space types; the errors every catchsim area shares come with them (catchsim/core/errors.hpp).

#include "catchsim/core/errors.hpp"

#include <Eigen/Core>

namespace catchsim {

/// Number of degrees of freedom: UR10 joints 1-6, then base x and y (the paper's q = [q_a, q_b]).
inline constexpr int kDof = 8;
inline constexpr int kArmDof = 6;
inline constexpr int kBaseX = 6;
inline constexpr int kBaseY = 7;
inline constexpr double kPi = 3.14159265358979323846;

using JointVector = Eigen::Matrix<double, kDof, 1>;
using ArmVector = Eigen::Matrix<double, kArmDof, 1>;

}  // namespace catchsim
