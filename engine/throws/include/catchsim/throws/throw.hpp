#pragma once
/// A throw: what starts a trial. Upstream of the simulation: throw -> trial -> record.

#include "catchsim/robot/robot_model.hpp"

#include <Eigen/Core>

#include <string>

namespace catchsim {

/// A throw: the ball's release state in the world at t = 0.
struct Throw {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();  ///< m
  Eigen::Vector3d v = Eigen::Vector3d::Zero();  ///< m/s

  void fields(fields::Archive& a);
};

/// As JSON {"p": [..], "v": [..]} (replay headers, golden cases); reading requires both, finite.
std::string throw_json(const Throw& t);
Throw throw_from_json(const std::string& text, const std::string& where);

/// A fig5-like throw: released 1.5 m high from (2.8, 2.8) towards the start catch point, reaching
/// it after 1 s at about 6 m/s.
Throw nominal_throw(const RobotModel& model);

}  // namespace catchsim
