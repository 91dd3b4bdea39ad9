#pragma once
/// A throw: what starts a trial. Upstream of the simulation: throw -> trial -> record.

#include "catchsim/robot/robot_model.hpp"

#include <Eigen/Core>

namespace catchsim {

/// A throw: the ball's release state in the world at t = 0.
struct Throw {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
};

/// A fig5-like throw: released 1.5 m high from (2.8, 2.8) towards the start catch point, reaching
/// it after 1 s at about 6 m/s.
Throw nominal_throw(const RobotModel& model);

}  // namespace catchsim
