#pragma once
/// Named throw distributions, from config files under assets/throws/. A throw is resolved from
/// (distribution, campaign seed, trial index) alone, so it never depends on worker count or order.

#include "catchsim/throws/throw.hpp"
#include "catchsim/core/fields.hpp"
#include "catchsim/robot/robot_model.hpp"

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

namespace catchsim {

/// Gaussian in each axis.
struct Gaussian3 {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d sigma = Eigen::Vector3d::Zero();

  void fields(fields::Archive& a);
};

/// The paper's Table I benchmark throws (which it specifies only as "reach a sphere centred on
/// the end effector after 0.7 s"): the ball state at the planning instant t = 0, at a height drawn
/// uniformly, flying horizontally at a uniform speed from the start normal's azimuth +- a spread,
/// so that it passes a point drawn uniformly in the sphere around the start catch point at
/// arrival_time. Every value comes from the distribution file.
struct SphereArrival {
  double arrival_time = 0.0;  ///< s after t = 0
  double sphere_radius = 0.0;  ///< m
  double height_min = 0.0, height_max = 0.0;  ///< ball height at t = 0, m
  double speed_min = 0.0, speed_max = 0.0;    ///< horizontal speed, m/s
  double azimuth_spread_deg = 0.0;

  void fields(fields::Archive& a);
};

/// Throws released from a ring of distances and heights around the robot's start catch point that
/// pass a point drawn uniformly in a sphere around it at arrival_time (issue 16's hard planning
/// set): the ball state at t = 0 is the release, so a planner sees the whole flight.
struct SphereThrow {
  double arrival_time = 0.0;   ///< s after release
  double sphere_radius = 0.0;  ///< m
  double height_min = 0.0, height_max = 0.0;      ///< release height, m
  double distance_min = 0.0, distance_max = 0.0;  ///< horizontal distance from the arrival point, m
  double azimuth_deg = 0.0;         ///< world azimuth of the release seen from the arrival point
  double azimuth_spread_deg = 0.0;  ///< +- around azimuth_deg, uniform

  void fields(fields::Archive& a);
};

struct ThrowDistribution {
  enum class Kind {
    Thrower,        ///< a release point, an aim point the ball passes after the flight time
    SphereArrival,  ///< the Table I set, relative to the robot's start catch point
    SphereThrow,    ///< released around the robot, through a sphere at its start catch point
  };
  std::string name;
  std::string description;
  std::string source;
  Kind kind = Kind::Thrower;
  // Kind::Thrower
  Gaussian3 release;
  Gaussian3 aim;
  double flight_mean = 1.0, flight_sigma = 0.0, flight_min = 0.5, flight_max = 1.5;
  // Kind::SphereArrival, with the start catch point and normal azimuth of the robot it was loaded for
  SphereArrival sphere;
  // Kind::SphereThrow
  SphereThrow sphere_throw;
  // Both sphere kinds
  Eigen::Vector3d sphere_center_W = Eigen::Vector3d::Zero();
  double approach_azimuth = 0.0;  ///< rad

  /// The file's fields, by kind.
  void fields(fields::Archive& a);
};

/// Every field within its range, the min-max pairs ordered, a release above the floor; InputError
/// "where: field: what".
void validate_distribution(const ThrowDistribution& d, const std::string& where);

/// Reads and validates a distribution file for `model`; throws InputError naming the file, field
/// and value.
ThrowDistribution load_throw_distribution(const std::string& path, const RobotModel& model);

/// Finds a named distribution in assets_dir/throws/NAME.json, or reads NAME as a path.
ThrowDistribution find_throw_distribution(const std::string& assets_dir, const std::string& name_or_path,
                                          const RobotModel& model);

/// One line describing how the distribution draws its throws.
std::string describe(const ThrowDistribution& d);

/// A drawn throw: the release state, and the aim point it passes through after flight_time.
struct ResolvedThrow {
  Throw release;
  Eigen::Vector3d aim = Eigen::Vector3d::Zero();
  double flight_time = 0.0;
};

/// Throw `index` of the distribution for `seed`.
ResolvedThrow resolve_throw(const ThrowDistribution& d, std::uint64_t seed, std::uint64_t index);

/// Statistics a user checks before running a distribution.
struct ThrowStats {
  int count = 0;
  double speed_mean = 0, speed_min = 0, speed_max = 0;     ///< release speed, m/s
  double flight_mean = 0, flight_min = 0, flight_max = 0;  ///< time from release to the aim point, s
  Eigen::Vector3d release_mean = Eigen::Vector3d::Zero(), release_std = Eigen::Vector3d::Zero();
  Eigen::Vector3d arrival_mean = Eigen::Vector3d::Zero(), arrival_std = Eigen::Vector3d::Zero();
};

ThrowStats throw_statistics(const ThrowDistribution& d, std::uint64_t seed, int count);
void print_throw_statistics(const ThrowDistribution& d, const ThrowStats& s, std::uint64_t seed, std::ostream& out);

}  // namespace catchsim
