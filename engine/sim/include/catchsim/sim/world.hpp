#pragma once
/// The Bullet world of one trial: the robot as a btMultiBody built from a validated description,
/// a ball, and the floor. Fixed steps, double precision, no sleeping, deterministic pair order.
/// Bullet stays behind this interface.

#include "catchsim/sim/robot_description.hpp"
#include "catchsim/sim/surfaces.hpp"
#include "catchsim/core/fields.hpp"
#include "catchsim/robot/robot_model.hpp"

#include <Eigen/Geometry>

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace catchsim {

/// The thrown ball (assets/balls/): its size, mass and inertia, its material (its row in the
/// pair table, which says how it meets each surface), and its air drag, optional.
struct BallParams {
  std::string name;      ///< as its file names it ("tennis"); for reading, not physics
  /// Its row in the pair table. Empty for a ball file from before the pair table: its contacts
  /// keep Bullet's product rule with its restitution and friction (product_rule, LegacyBodies).
  std::string material;
  double radius = 0.033;
  double mass = 0.057;
  /// The moment of inertia over m r^2: 0.4 for a solid sphere (Bullet's), 2/3 for a thin shell.
  double inertia_factor = 0.4;
  double restitution = 0.7;  ///< a ball without a material only
  double friction = 0.6;     ///< a ball without a material only
  bool drag = false;
  double drag_coefficient = 0.55;
  double air_density = 1.2;
  /// The ball's spin at release, rad/s, world frame; from then on Bullet's (contacts change it).
  Eigen::Vector3d spin = Eigen::Vector3d::Zero();
  /// The Magnus force of the spin, F = lift_slope 0.5 rho A r (omega x v): a lift coefficient
  /// lift_slope times the spin parameter r |omega| / |v|, as for a sphere at low spin.
  bool magnus = false;
  double lift_slope = 1.0;

  /// Drag deceleration per squared speed, 0.5 rho Cd A / m (1/m).
  double drag_per_speed_sq() const;
  void fields(fields::Archive& a);
  void validate() const;
};

/// How the ball's contacts with the robot are solved. Measured by dropping the ball into the cup
/// at 2-8 m/s (tests/world_test.cpp): with Bullet's defaults at 1 kHz it sank 5.6 mm at 8 m/s and
/// was pushed back out; with these it sinks at most 0.18 mm and rebounds within 6 % of the
/// configured restitution. Bullet's multibody contacts (btMultiBodyConstraintSolver::
/// setupMultiBodyContactConstraint) take neither split impulse nor m_erp: only m_erp2.
struct ContactParams {
  /// Error reduction of robot contacts per step (Bullet's default 0.2 pushes a penetrating ball
  /// out at 0.2 x depth / step, far above its restitution); a little keeps resting depth from
  /// creeping.
  double erp2 = 0.002;
  /// Contact points farther than this apart are not solved, m. Bullet's default solves those
  /// within its breaking threshold (~1.1 mm for the ball) as speculative contacts, which stop an
  /// arriving ball dead whatever its restitution.
  double processing_threshold = 0.0;
  /// The physics step: physics_dt far from the robot; near it, as fine as keeps the ball's
  /// approach to a link (along its normal) within penetration_budget per step, down to
  /// finest_physics_dt. Both divide the control step. Deterministic: the step follows from the
  /// state alone.
  /// The budget is the coarsest whose rates a finer one keeps: in the bottle (--profile lab, 300
  /// fig5 throws, DS), where the ball bounces about the shoulder's pieces at a few m/s, 0.2 and
  /// 0.1 mm caught 39.3 and 33.3 %, 0.05, 0.025 and 0.0125 mm 28.0, 27.3 and 25.3 %; the step far
  /// from the robot changes nothing (0.25 ms there: 34.0 % at 0.1 mm).
  double physics_dt = 1e-3;          ///< s
  double finest_physics_dt = 2e-5;   ///< s
  double penetration_budget = 0.00005;  ///< m
  /// Slack on "the ball could reach a shape within this control step" beyond its relative motion:
  /// the links' and the ball's accelerations move them 5 um in 1 ms at 10 m/s^2 (the arm's and
  /// gravity's). Recordings made before it allowed 5 mm, which refined control steps in which the
  /// ball could not reach the shape.
  double reach_margin = 0.0005;  ///< m
  /// Sequential-impulse iterations per physics step, for contacts and the joint motors alike: at
  /// most solver_iterations, stopping once the squared impulse change of an iteration is below
  /// solver_residual ((N s)^2). At Bullet's fixed 10 the motors fall short of their commands where
  /// the arm reverses (the chain's coupling), and as they catch up the joints' measured
  /// accelerations exceed Table II by up to 12 % over 10 ms (fig5 throw 76, DS: 1.123); at 15, 50,
  /// or up to 30 stopping at 1e-7 they measure the same within 0.3 % (1.024, 1.025, 1.030 over
  /// 100 throws), and the early stop costs no more than Bullet's 10.
  int solver_iterations = 30;
  double solver_residual = 1e-7;
  /// The finer step near the floor too, as near the robot: a ball that bounces off the floor
  /// rebounds as its pair says (recordings from before the pair table ended at the floor).
  bool step_near_floor = true;
  /// Each step's solve starts from the last step's impulses (Bullet's articulated warm start,
  /// factor 1), so that it reaches solver_residual in fewer iterations: the motors hold nearly
  /// the same torques from one step to the next. Recordings from before it solved from zero.
  bool warm_start = true;
  /// Bullet's dynamic AABB tree over each link's shapes, so that the ball's pairs with a cup of
  /// many pieces are culled rather than scanned; only the order of its contacts changes.
  /// Recordings from before scanned them.
  bool shape_tree = true;
  /// A link on a fixed joint (the arm's mount on the base, the cup on the flange) rides on its
  /// parent's Bullet body, its mass and shapes added to it: the articulated-body passes and every
  /// constraint row's response cost a pass over the bodies. Recordings from before had a body
  /// for every link.
  bool merge_fixed_links = true;
  /// A physics step in which no joint is at its stop and the ball touches no link, or rests on one
  /// (closing no faster than Bullet's restitution threshold), gives each motor the torque that
  /// reaches its velocity target (the arm's inverse dynamics, one pass over the chain), when every
  /// such torque is within its joint's effort; the joints then take their targets. A resting
  /// ball's contact is solved against its links so moving, which take no impulse, and the motors'
  /// torques add its push on them; past an effort that step is solved again as rows. Otherwise,
  /// and always when off, the motors are constraint rows that the sequential-impulse solver takes
  /// towards their targets with the contacts. Recordings from before solved every step's rows.
  bool direct_motors = true;

  /// Bullet's own solver settings: what a recording without them was made with.
  static constexpr int kBulletIterations = 10;
  static constexpr double kBulletResidual = 0.0;
  /// What catchsim had before this contact model (Bullet's defaults, one physics step per
  /// control step of `dt`): what a recording without a "contact" object was made with.
  static ContactParams bullet_defaults(double dt) {
    return {0.2, 0.1, dt, dt, 0.0008, 0.005, kBulletIterations, kBulletResidual, false, false, false, false, false};
  }
  /// The same physics with every step `factor` times finer: for convergence checks.
  ContactParams refined(int factor) const;
  void fields(fields::Archive& a);
};

struct WorldParams {
  double dt = 1e-3;  ///< fixed control step, s; the physics steps divide it (contact)
  BallParams ball;
  ContactParams contact;
  /// How the ball meets the floor, and the robot's links but the cup (whose surface is the cup
  /// description's): the pair table's values for the ball's material and theirs.
  SurfaceContact floor{"rigid", 0.0, 1.0, 0.0, 0.0};
  SurfaceContact links{"rigid", 0.0, 1.0, 0.0, 0.0};
  std::string cup_link = "cup";
  /// Read from a recording made before the pair table: its cup's product-rule surface, which
  /// the trial configuration moves to the cup (TrialConfig::shared_fields). Never written.
  std::optional<SurfaceContact> legacy_cup_surface;

  /// Physics steps per control step far from the robot and at the finest.
  int min_substeps() const;
  int max_substeps() const;
  void fields(fields::Archive& a);
  void validate() const;
};

/// A bounce of the ball: a contact point it closed on faster than Bullet's restitution threshold
/// (0.2 m/s), in one physics step.
struct BallImpact {
  double t = 0.0;       ///< the end of the physics step, s
  int link = -1;        ///< the description link of the shape touched; -1 for the floor
  std::string surface;  ///< its material
  double speed = 0.0;   ///< the normal approach speed, m/s
  double impulse = 0.0; ///< the normal impulse the solver applied, N s
  double restitution = 0.0;  ///< the pair's at that speed
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< where, in the world
};

/// What the ball touched during the last step (over all its physics steps).
struct BallContacts {
  bool floor = false;
  bool robot = false;  ///< any robot link
  int robot_link = -1; ///< description link index of one touched link
  /// The solver pushed between the ball and the robot, touching or not: a speculative contact
  /// (within about a millimetre) stops an arriving ball while a gap remains.
  bool robot_impulse = false;
  /// How far the ball sank into the robot at its deepest during the step, m (0 if it did not).
  double penetration = 0.0;
  double floor_penetration = 0.0;  ///< the same into the floor
  std::vector<BallImpact> impacts;  ///< its bounces, in order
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
  /// The ball's position, velocity and spin (rad/s, world frame).
  void set_ball_state(const Eigen::Vector3d& p, const Eigen::Vector3d& v,
                      const Eigen::Vector3d& spin = Eigen::Vector3d::Zero());
  /// Velocity targets for the joint motors (each bounded by its joint's effort).
  void command_velocities(const JointVector& qd);
  /// Each motor's velocity loop: a joint whose time constant is tau > 0 closes 1 - exp(-h / tau)
  /// of its velocity error in a physics step of h, within its torque limit, so it follows its
  /// command with that lag and gives way to an impulse from outside; 0 (the default) holds the
  /// target exactly, within the torque limit.
  void set_motor_time_constants(const JointVector& tau);
  /// Advances by one step of params.dt.
  void step();

  double time() const;
  JointVector joint_positions() const;
  JointVector joint_velocities() const;
  Eigen::Vector3d ball_position() const;
  Eigen::Vector3d ball_velocity() const;
  Eigen::Vector3d ball_spin() const;  ///< rad/s, world frame
  BallContacts ball_contacts() const;
  /// World pose of a description link's frame (the URDF link frame, not its COM frame).
  Eigen::Isometry3d link_frame(int link) const;
  /// World velocity of the point p_W moving with a description link.
  Eigen::Vector3d link_point_velocity(int link, const Eigen::Vector3d& p_W) const;
  /// Physics steps in the last control step.
  int last_substeps() const;
  /// Physics steps so far whose motors were solved directly (ContactParams::direct_motors).
  long direct_motor_steps() const;
  /// The largest torque (or force, for the base) each joint's motor applied in one physics step of
  /// the last step: |impulse| / h.
  JointVector last_peak_efforts() const;
  /// True when some motor applied its joint's whole effort in a physics step of the last step: it
  /// could not hold its target, as after a knock from the ball until it has recovered the speed.
  bool last_step_at_effort_limit() const;
  /// Called after every physics step with what the ball touched in it (for measurements finer
  /// than a control step, such as a rebound's speed right after the impact).
  void set_physics_step_observer(std::function<void(const BallContacts&)> observer);
  /// False as soon as any position or velocity, of the robot or the ball, is not finite.
  bool state_finite() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace catchsim
