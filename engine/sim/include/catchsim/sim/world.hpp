#pragma once
/// The Bullet world of one trial: the robot as a btMultiBody built from a validated description,
/// a ball, and the floor. Fixed steps, double precision, no sleeping, deterministic pair order.
/// Bullet stays behind this interface.

#include "catchsim/sim/robot_description.hpp"
#include "catchsim/robot/fields.hpp"
#include "catchsim/robot/robot_model.hpp"

#include <Eigen/Geometry>

#include <memory>
#include <string>

namespace catchsim {

/// The thrown ball: tennis-ball-like by default; quadratic air drag optional.
struct BallParams {
  double radius = 0.033;
  double mass = 0.057;
  double restitution = 0.7;
  double friction = 0.6;
  bool drag = false;
  double drag_coefficient = 0.55;
  double air_density = 1.2;

  /// Drag deceleration per squared speed, 0.5 rho Cd A / m (1/m).
  double drag_per_speed_sq() const;
  void fields(fields::Archive& a);
  void validate() const;
};

struct WorldParams {
  double dt = 1e-3;  ///< fixed step, s
  BallParams ball;
  double floor_restitution = 0.5;
  double floor_friction = 0.8;
  double robot_restitution = 0.3;  ///< links other than the cup
  double robot_friction = 0.8;
  /// The cup is lined (the paper's bottle absorbs the impact); Bullet multiplies this by the
  /// ball's restitution.
  double cup_restitution = 0.05;
  double cup_friction = 1.0;
  std::string cup_link = "cup";

  void fields(fields::Archive& a);
  void validate() const;
};

/// What the ball touched during the last step.
struct BallContacts {
  bool floor = false;
  bool robot = false;  ///< any robot link
  int robot_link = -1; ///< description link index of one touched link
  /// The solver pushed between the ball and the robot, touching or not: a speculative contact
  /// (within about a millimetre) stops an arriving ball while a gap remains.
  bool robot_impulse = false;
};

/// The physics engine as it affects results, e.g. "bullet 325 double" (for build fingerprints).
std::string physics_engine_version();

class World {
 public:
  /// Builds the world; the description's moving joints must be named as the model's joints.
  World(const RobotDescription& description, const RobotModel& model, const WorldParams& params);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  void set_robot_state(const JointVector& q, const JointVector& qd);
  void set_ball_state(const Eigen::Vector3d& p, const Eigen::Vector3d& v);
  /// Velocity targets for the joint motors (each bounded by its joint's effort).
  void command_velocities(const JointVector& qd);
  /// Advances by one step of params.dt.
  void step();

  double time() const;
  JointVector joint_positions() const;
  JointVector joint_velocities() const;
  Eigen::Vector3d ball_position() const;
  Eigen::Vector3d ball_velocity() const;
  BallContacts ball_contacts() const;
  /// World pose of a description link's frame (the URDF link frame, not its COM frame).
  Eigen::Isometry3d link_frame(int link) const;
  /// False as soon as any position or velocity, of the robot or the ball, is not finite.
  bool state_finite() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace catchsim
