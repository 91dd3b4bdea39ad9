#include "catchsim/sim/world.hpp"

#include "inverse_dynamics.hpp"

#include "catchsim/sim/mesh.hpp"
#include "catchsim/planners/ball.hpp"
#include "catchsim/robot/types.hpp"

#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkPairDetector.h>
#include <BulletCollision/NarrowPhaseCollision/btPointCollector.h>
#include <BulletCollision/NarrowPhaseCollision/btVoronoiSimplexSolver.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <new>
#include <vector>

namespace catchsim {
namespace {

/// Bullet's own allocator returns null when memory runs out and Bullet then writes through it (a
/// campaign under `ulimit -v` crashed in btDefaultCollisionConfiguration); this one throws
/// std::bad_alloc instead, which reaches the trial's caller as an out-of-memory error.
void* checked_alloc(std::size_t size) {
  void* p = std::malloc(size);
  if (p == nullptr && size > 0) throw std::bad_alloc();
  return p;
}

void install_bullet_allocator() {
  static const bool installed = (btAlignedAllocSetCustom(checked_alloc, std::free), true);
  (void)installed;
}

constexpr int kGroupFloor = 1;
constexpr int kGroupRobot = 2;
constexpr int kGroupBall = 4;
// Bullet's default margin (0.04 m) is thicker than the cup wall and the ball; keep it small.
constexpr double kMargin = 0.0005;

btVector3 bt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
Eigen::Vector3d eig(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

btTransform bt(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  return btTransform(btQuaternion(q.x(), q.y(), q.z(), q.w()), bt(Eigen::Vector3d(X.translation())));
}

Eigen::Isometry3d eig(const btTransform& T) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const btQuaternion q = T.getRotation();
  X.linear() = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).toRotationMatrix();
  X.translation() = eig(T.getOrigin());
  return X;
}

/// The principal inertial frame of a link (X_LC) and its principal moments: Bullet wants the link
/// body frame at the COM with a diagonal inertia.
void principal_frame(const LinkDescription& link, Eigen::Isometry3d& X_LC, Eigen::Vector3d& moments) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig_solver(link.inertia);
  Eigen::Matrix3d R = eig_solver.eigenvectors();
  if (R.determinant() < 0.0) R.col(2) = -R.col(2);
  X_LC = link.X_LI;
  X_LC.linear() = link.X_LI.linear() * R;
  moments = eig_solver.eigenvalues();
}

/// The Bullet shape of one collision shape, in the shape's own frame.
std::unique_ptr<btCollisionShape> make_collision_shape(const Shape& s) {
  std::unique_ptr<btCollisionShape> shape;
  switch (s.type) {
    case ShapeType::Box: shape = std::make_unique<btBoxShape>(bt(Eigen::Vector3d(0.5 * s.box_size))); break;
    case ShapeType::Cylinder:
      shape = std::make_unique<btCylinderShapeZ>(btVector3(s.radius, s.radius, 0.5 * s.length));
      break;
    case ShapeType::Sphere: shape = std::make_unique<btSphereShape>(s.radius); break;
    case ShapeType::Mesh: {
      const Mesh mesh = s.mesh ? *s.mesh : load_mesh(s.mesh_path);
      auto hull = std::make_unique<btConvexHullShape>();
      for (const Eigen::Vector3f& v : mesh.vertices)
        hull->addPoint(bt(Eigen::Vector3d(v.cast<double>().cwiseProduct(s.mesh_scale))), false);
      hull->recalcLocalAabb();
      shape = std::move(hull);
      break;
    }
  }
  return shape;
}

/// The description joint that drives model joint k, checked to be of the model's kind.
const JointDescription& dof_joint(const RobotDescription& d, const RobotModel& model, int k) {
  const std::string& name = model.joints[static_cast<std::size_t>(k)].name;
  const int ji = d.joint_index(name);
  if (ji < 0) throw InputError(d.source + ": no joint named '" + name + "' (from " + model.source + ")");
  const JointDescription& j = d.joints[static_cast<std::size_t>(ji)];
  const JointKind expected = k < kArmDof ? JointKind::Revolute : JointKind::Prismatic;
  if (j.kind != expected)
    throw InputError(d.source + ": joint '" + name + "' must be " +
                     (expected == JointKind::Revolute ? "revolute" : "prismatic") + " as in " + model.source);
  return j;
}

/// The world velocity of the point p moving with Bullet link i, from the tree's link velocities
/// (compTreeLinkVelocities: index i + 1, in the link's frame).
btVector3 point_velocity(const btMultiBody& robot, const btAlignedObjectArray<btVector3>& omega,
                         const btAlignedObjectArray<btVector3>& vel, int i, const btVector3& p) {
  const btVector3 com = robot.getLink(i).m_cachedWorldTransform.getOrigin();
  return robot.localDirToWorld(i, vel[i + 1]) + robot.localDirToWorld(i, omega[i + 1]).cross(p - com);
}

/// Whether the point p is within r of the box [lo, hi].
bool within(const btVector3& p, btScalar r, const btVector3& lo, const btVector3& hi) {
  btVector3 nearest = p;
  nearest.setMax(lo);
  nearest.setMin(hi);
  return (nearest - p).length2() <= r * r;
}

/// How a physics step solves the robot's motors (direct_motors).
enum class MotorSolve {
  Rows,    ///< as constraint rows beside the contacts'
  Direct,  ///< the joints already at their targets, nothing touching the robot
  Held,    ///< as Direct, with the ball resting on links that stand in for themselves at no dof
};

/// Bullet's multibody world with hooks after collision detection and around the solver: before it,
/// the ball's contact points take their pair's restitution and friction (Bullet would have
/// multiplied the two bodies' values), and the robot's motors are set up. When the robot's
/// velocities have been stepped there, the robot sits the solve out: Bullet's articulated-body
/// pass would only find the velocities it was given. A held step's hook after the solve says
/// whether the motors held the arm within their efforts; if not, the step is solved again, as rows.
class PairedWorld final : public btMultiBodyDynamicsWorld {
 public:
  using btMultiBodyDynamicsWorld::btMultiBodyDynamicsWorld;
  std::function<MotorSolve()> before_solve;
  std::function<bool()> after_held_solve;
  btMultiBody* robot = nullptr;

 protected:
  // Bullet's multibody world also predicts every link's pose at the step's end (its colliders'
  // interpolation transforms). Only continuous collision reads them, and only for rigid bodies:
  // the ball sweeps against the links' present poses. So the rigid bodies' prediction alone.
  void predictUnconstraintMotion(btScalar dt) override { btDiscreteDynamicsWorld::predictUnconstraintMotion(dt); }

  void solveConstraints(btContactSolverInfo& info) override {
    const MotorSolve how = before_solve();
    if (how == MotorSolve::Rows) {
      btMultiBodyDynamicsWorld::solveConstraints(info);
      return;
    }
    solve_without_robot(info);
    if (how == MotorSolve::Held && !after_held_solve()) btMultiBodyDynamicsWorld::solveConstraints(info);
  }

 private:
  btAlignedObjectArray<btMultiBodyConstraint*> stashed;

  // Bullet's world keeps its multibodies and their constraints in lists and nothing else of them:
  // out of them for the solve, the robot keeps its colliders and place in every other pass, and its
  // motors, which make no rows in such a step, cost no island sorting.
  void solve_without_robot(btContactSolverInfo& info) {
    removeMultiBody(robot);
    stashed.copyFromArray(m_multiBodyConstraints);
    m_multiBodyConstraints.resize(0);
    struct Restore {
      PairedWorld& w;
      ~Restore() {
        w.m_multiBodyConstraints.copyFromArray(w.stashed);
        w.addMultiBody(w.robot);
      }
    } restore{*this};
    btMultiBodyDynamicsWorld::solveConstraints(info);
  }
};

/// A joint's velocity motor: one constraint row on the joint's own velocity, bounded by the drive's
/// impulse in a physics step. Bullet's btMultiBodyJointMotor names the multibody as both of its
/// bodies and sets up the row's response for each, the second with a zero Jacobian: the same row
/// at twice the cost. This one names it once; its row's target, bounds and response are the same.
class JointVelocityMotor final : public btMultiBodyConstraint {
 public:
  JointVelocityMotor(btMultiBody* body, int link, double max_impulse)
      : btMultiBodyConstraint(body, nullptr, link, -1, 1, true, MULTIBODY_CONSTRAINT_1DOF_JOINT_MOTOR) {
    m_maxAppliedImpulse = max_impulse;
  }
  void setVelocityTarget(double v) { target_ = v; }
  double velocityTarget() const { return target_; }
  /// Whether the motor is a row of this step's solve (else its torque is applied directly).
  bool as_rows = true;

  void finalizeMultiDof() override {
    allocateJacobiansMultiDof();
    jacobianA(0)[6 + m_bodyA->getLink(m_linkA).m_dofOffset] = 1;
    m_numDofsFinalized = m_jacSizeBoth;
  }
  int getIslandIdA() const override {
    const btMultiBodyLinkCollider* c = m_bodyA->getLink(m_linkA).m_collider;
    return c != nullptr ? c->getIslandTag() : -1;
  }
  int getIslandIdB() const override { return getIslandIdA(); }
  void debugDraw(btIDebugDraw*) override {}

  void createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                            const btContactSolverInfo& info) override {
    if (m_numDofsFinalized != m_jacSizeBoth) finalizeMultiDof();
    if (m_maxAppliedImpulse == 0.0 || !as_rows) return;
    btMultiBodySolverConstraint& row = rows.expandNonInitializing();
    // The other side of the row is the fixed world: it takes no impulse.
    row.m_solverBodyIdA = row.m_solverBodyIdB = data.m_fixedBodyId;
    const double v = m_bodyA->getJointVelMultiDof(m_linkA)[0];
    // The velocity after the step, written as Bullet's motor computes it (with no position term).
    const double rhs = v + (target_ - v);
    const btVector3 zero(0, 0, 0);
    fillMultiBodyConstraint(row, data, jacobianA(0), nullptr, zero, zero, zero, zero, 0.0, info, -m_maxAppliedImpulse,
                            m_maxAppliedImpulse, false, 1, false, rhs);
    row.m_orgConstraint = this;
    row.m_orgDofIndex = 0;
    const btMultibodyLink& link = m_bodyA->getLink(m_linkA);
    const btQuaternion& R = link.m_cachedWorldTransform.getRotation();
    if (link.m_jointType == btMultibodyLink::eRevolute) {
      const btVector3 axis = quatRotate(R, link.m_axes[0].m_topVec);
      row.m_contactNormal1.setZero();
      row.m_contactNormal2.setZero();
      row.m_relpos1CrossNormal = axis;
      row.m_relpos2CrossNormal = -axis;
    } else {
      const btVector3 axis = quatRotate(R, link.m_axes[0].m_bottomVec);
      row.m_contactNormal1 = axis;
      row.m_contactNormal2 = -axis;
      row.m_relpos1CrossNormal.setZero();
      row.m_relpos2CrossNormal.setZero();
    }
  }

 private:
  double target_ = 0.0;
};

}  // namespace

double BallParams::drag_per_speed_sq() const {
  return 0.5 * air_density * drag_coefficient * kPi * radius * radius / mass;
}

void BallParams::fields(fields::Archive& a) {
  // Optional: a ball file from before the pair table has neither.
  a.text("name", name, fields::Need::Optional);
  a.text("material", material, fields::Need::Optional);
  a.number("radius", radius, fields::above_up_to(0.0, 1.0));
  a.number("mass", mass, fields::above_up_to(0.0, 100.0));
  a.number("inertia_factor", inertia_factor, fields::above_up_to(0.0, 1.0), fields::Need::Optional);
  if (material.empty()) {
    a.number("restitution", restitution, fields::closed(0.0, 1.0));
    a.number("friction", friction, fields::closed(0.0, 10.0));
  } else {
    const std::string why = "a ball with a material ('" + material +
                            "') meets each surface as the pair table says (world.floor, world.links, cup.surface); "
                            "its own restitution and friction would do nothing";
    a.refuse("restitution", why);
    a.refuse("friction", why);
  }
  a.boolean("drag", drag);
  a.number("drag_coefficient", drag_coefficient, fields::above_up_to(0.0, 10.0));
  a.number("air_density", air_density, fields::above_up_to(0.0, 100.0));
  // Optional: recordings made before them have none, and were made without spin.
  a.vector3("spin", spin, fields::closed(-1e4, 1e4), fields::Need::Optional);
  a.boolean("magnus", magnus, fields::Need::Optional);
  a.number("lift_slope", lift_slope, fields::closed(0.0, 10.0), fields::Need::Optional);
}

void BallParams::validate() const { fields::validate(fields::of(*this), "ball"); }

void ContactParams::fields(fields::Archive& a) {
  a.number("erp2", erp2, fields::closed(0.0, 1.0));
  a.number("processing_threshold", processing_threshold, fields::closed(0.0, 0.1));
  a.number("physics_dt", physics_dt, fields::closed(1e-6, 0.1));
  a.number("finest_physics_dt", finest_physics_dt, fields::closed(1e-6, 0.1));
  a.number("penetration_budget", penetration_budget, fields::above_up_to(0.0, 0.1));
  // Recordings made before it allowed 5 mm.
  if (a.reading_whole()) reach_margin = 0.005;
  a.number("reach_margin", reach_margin, fields::closed(0.0, 0.1), fields::Need::Optional);
  // Recordings made before it was a setting ran Bullet's own.
  if (a.reading_whole()) {
    solver_iterations = kBulletIterations;
    solver_residual = kBulletResidual;
  }
  a.integer("solver_iterations", solver_iterations, 1, 1000, fields::Need::Optional);
  a.number("solver_residual", solver_residual, fields::closed(0.0, 1.0), fields::Need::Optional);
  // Recordings made before it ended their trials at the floor, with no finer step there.
  if (a.reading_whole()) step_near_floor = warm_start = shape_tree = merge_fixed_links = direct_motors = false;
  a.boolean("step_near_floor", step_near_floor, fields::Need::Optional);
  a.boolean("warm_start", warm_start, fields::Need::Optional);
  a.boolean("shape_tree", shape_tree, fields::Need::Optional);
  a.boolean("merge_fixed_links", merge_fixed_links, fields::Need::Optional);
  a.boolean("direct_motors", direct_motors, fields::Need::Optional);
}

ContactParams ContactParams::refined(int factor) const {
  ContactParams c = *this;
  c.physics_dt /= factor;
  c.finest_physics_dt /= factor;
  c.penetration_budget /= factor;
  return c;
}

void WorldParams::fields(fields::Archive& a) {
  a.number("dt", dt, fields::closed(1e-4, 0.02));
  a.object("ball", ball);
  // A whole file without it was recorded before the contact model, and re-simulates with what
  // it was made with; a partial configuration without it keeps the current model.
  bool has_contact = true;
  a.nested("contact", [&](fields::Archive& c) { contact.fields(c); }, fields::Need::Optional, &has_contact);
  if (a.reading_whole() && !has_contact) contact = ContactParams::bullet_defaults(dt);
  bool has_floor = true, has_links = true;
  a.nested("floor", [&](fields::Archive& f) { floor.fields(f); }, fields::Need::Optional, &has_floor);
  a.nested("links", [&](fields::Archive& f) { links.fields(f); }, fields::Need::Optional, &has_links);
  static const char* const kBodies[] = {"floor_restitution", "floor_friction", "robot_restitution",
                                        "robot_friction",    "cup_restitution", "cup_friction"};
  if (a.reading_whole() && !has_floor && !has_links) {
    // A recording from before the pair table: Bullet multiplied these by the ball's values.
    double body[6] = {};
    for (int i = 0; i < 6; ++i)
      a.number(kBodies[i], body[i], i % 2 == 0 ? fields::closed(0.0, 1.0) : fields::closed(0.0, 10.0));
    floor = product_rule(ball.restitution, ball.friction, body[0], body[1]);
    links = product_rule(ball.restitution, ball.friction, body[2], body[3]);
    legacy_cup_surface = product_rule(ball.restitution, ball.friction, body[4], body[5]);
  } else {
    if (a.reading_whole() && has_floor != has_links)
      a.refuse(has_floor ? "floor" : "links", "world.floor and world.links come together");
    for (const char* key : kBodies)
      a.refuse(key, "the ball meets each surface as its pair in the pair table says: world.floor, world.links and "
                    "cup.surface hold the pairs' restitution and friction");
  }
  a.text("cup_link", cup_link);
}

void WorldParams::validate() const {
  fields::validate(fields::of(*this), "world");
  floor.validate("world.floor");
  links.validate("world.links");
  // At most 1000 physics steps per control step: past that a control step costs seconds.
  auto steps_in_dt = [&](const char* key, double h) {
    const double n = dt / h;
    if (n > 1000.5 || std::abs(n - std::round(n)) > 1e-6 * n)
      throw InputError("world.contact." + std::string(key) + ": must divide world.dt = " + format_value(dt) +
                       " into 1 to 1000 whole steps, got " + format_value(h),
                     "world.contact." + std::string(key));
    return static_cast<int>(std::round(n));
  };
  if (steps_in_dt("physics_dt", contact.physics_dt) > steps_in_dt("finest_physics_dt", contact.finest_physics_dt))
    throw InputError("world.contact.finest_physics_dt: must be at most world.contact.physics_dt = " +
                     format_value(contact.physics_dt) + ", got " + format_value(contact.finest_physics_dt),
                     "world.contact.finest_physics_dt");
}

int WorldParams::min_substeps() const { return static_cast<int>(std::round(dt / contact.physics_dt)); }
int WorldParams::max_substeps() const { return static_cast<int>(std::round(dt / contact.finest_physics_dt)); }

namespace {

/// Bullet's pools of contact manifolds and pair algorithms, sized for the ball's pairs: its
/// defaults (4096 of each) cost a world about 7 M instructions to clear, some 6 % of a trial's
/// physics. Past a pool's size Bullet allocates from the heap, with the same results.
btDefaultCollisionConstructionInfo collision_pools() {
  btDefaultCollisionConstructionInfo info;
  info.m_defaultMaxPersistentManifoldPoolSize = 64;
  info.m_defaultMaxCollisionAlgorithmPoolSize = 256;
  return info;
}

}  // namespace

struct World::Impl {
  ~Impl();
  WorldParams params;
  bool out_of_memory = false;  ///< an allocation failed in a step: see keep_out_of_memory
  btDefaultCollisionConfiguration config{collision_pools()};
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  PairedWorld world{&dispatcher, &broadphase, &solver, &config};

  std::unique_ptr<btMultiBody> robot;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  std::vector<std::unique_ptr<btMultiBodyConstraint>> constraints;
  std::array<JointVelocityMotor*, kDof> motors{};
  /// Each joint's limit, in the world only while the joint is at or past it: Bullet's limit makes
  /// a row only then, and a constraint without rows still costs its island sort and bookkeeping.
  std::array<btMultiBodyJointLimitConstraint*, kDof> limits{};
  std::array<bool, kDof> limit_in_world{};
  void update_limits();
  /// Scratch of the direct motor solve: joint accelerations and torques in Bullet's dof order.
  InverseDynamicsScratch id_scratch;
  btAlignedObjectArray<double> id_qdd, id_tau;
  /// This physics step's motors (direct_motors): the torques that reach their targets, if within
  /// their efforts and the ball touches no link or rests on it (`approach`, apply_surfaces');
  /// else rows.
  MotorSolve choose_motor_solve(double approach);
  long direct_steps = 0;
  /// Per collider, its stand-in while the ball rests on it and the motors hold the arm at its
  /// targets: a fixed-base multibody without links at the link's pose, moving with the link's
  /// velocity. The solver sets up the ball's rows against it as against the link, with the same
  /// contact model, and finds that it takes no impulse: a joint a motor holds at its target velocity
  /// gives way to no contact, so long as the motor's effort suffices (after_held_solve checks).
  std::vector<std::unique_ptr<btMultiBody>> stand_ins;
  /// The colliders whose stand-ins this step's solve uses, and their Bullet links.
  std::vector<std::pair<btMultiBodyLinkCollider*, int>> standing_in;
  /// What a held step's solve changes, kept to solve it again as rows.
  struct PointState {
    btManifoldPoint* pt;
    btScalar impulse, lateral1, lateral2, prev_rhs;
    btVector3 dir1, dir2;
    int flags;
  };
  std::vector<PointState> held_points;
  std::array<double, kDof> held_qd{};
  btVector3 held_v, held_w;
  btTransform held_X;
  void hold_ball();
  /// Whether the motors held the arm within their efforts, the ball's push on the links included.
  /// If so, each motor's impulse is its torque's; else the step is set back for a solve as rows.
  bool after_held_solve();
  JointVector peak_effort = JointVector::Zero();
  std::array<double, kDof> effort{};          ///< each motor's force or torque bound
  std::array<double, kDof> motor_tau{};       ///< each motor's velocity-loop time constant, s
  std::array<double, kDof> motor_command{};   ///< the velocity each motor is commanded
  std::array<int, kDof> dof_link{};           ///< Bullet link index of each model joint
  /// Per description link: the link whose Bullet body carries it (itself, or the nearest ancestor
  /// across fixed joints when they are merged), and its Bullet link (-1: the root).
  std::vector<int> owner, bullet_link;
  /// Per description link: its frame in the COM frame of the Bullet body that carries it.
  std::vector<Eigen::Isometry3d> X_CL;
  /// Per collider (one a Bullet link): the description link and the surface of each of its shapes.
  std::vector<std::vector<int>> child_link, child_surface;
  /// The ball's pair with each surface; a collision object's user index picks its own.
  std::vector<SurfaceContact> surfaces;
  /// The normal approach speed of each of the ball's contact points as the solver took them up.
  std::vector<std::pair<const btManifoldPoint*, double>> closing;

  std::unique_ptr<btSphereShape> ball_shape;
  std::unique_ptr<btDefaultMotionState> ball_motion;
  std::unique_ptr<btRigidBody> ball;
  btStaticPlaneShape floor_shape{btVector3(0, 0, 1), 0.0};
  std::unique_ptr<btCollisionObject> floor;

  long steps = 0;
  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_m;
  int substeps = 1;                     ///< physics steps per control step now in force
  int min_substeps = 1, max_substeps = 1;
  btAlignedObjectArray<btVector3> link_omega, link_vel;  ///< scratch: per link, in its frame
  btVoronoiSimplexSolver gjk_simplex;                    ///< scratch of the gap queries
  btGjkEpaPenetrationDepthSolver gjk_epa;
  BallContacts contacts;                ///< gathered over the last step's physics steps
  std::function<void(const BallContacts&)> physics_step_observer;

  double physics_dt() const { return params.dt / substeps; }
  /// Velocity offset of the leapfrog staggering: Bullet's ball velocity is the one at t + h/2.
  Eigen::Vector3d half_step_gravity() const { return Eigen::Vector3d(0, 0, 0.5 * kGravity * physics_dt()); }

  int choose_substeps();
  void use_substeps(int n);
  /// What the ball touched in the physics step that ended at t, and its bounces.
  BallContacts physics_step_contacts(double t);
  double apply_surfaces();
  void lag_motor_targets();

  /// Whether the links' cached frames (forwardKinematics) are those of the joints' positions now.
  bool kinematics_current = false;
  void forward_kinematics() {
    robot->forwardKinematics(scratch_q, scratch_m);
    kinematics_current = true;
  }
  void update_transforms() {
    forward_kinematics();
    robot->updateCollisionObjectWorldTransforms(scratch_q, scratch_m);
  }

  void build_multibody(const RobotDescription& d);
  void setup_link(const RobotDescription& d, const LinkDescription& body, std::size_t li,
                  std::vector<Eigen::Isometry3d>& X_LC);
  void add_motors_and_limits(const RobotDescription& d, const RobotModel& model);
  void add_link_colliders(const RobotDescription& d);
  /// Which of a robot collider's shapes a contact point touched, and that shape's description link.
  std::size_t touched_child(const btPersistentManifold& man, const btManifoldPoint& pt,
                            const btCollisionObject* col) const;
  int touched_link(const btPersistentManifold& man, const btManifoldPoint& pt, const btCollisionObject* col) const;
  /// The pair of the surface a contact point of the ball is on: the floor's, or its shape's link's.
  const SurfaceContact& surface_of(const btPersistentManifold& man, const btManifoldPoint& pt,
                                   const btCollisionObject* other) const;
  void add_ball();
  void add_floor();
};

/// The links a Bullet body carries (`members`, the first its owner), as one: their mass, centre of
/// mass and inertia about it in the owner's frame; X_OL is each link's frame in its owner's.
LinkDescription merged_body(const RobotDescription& d, const std::vector<int>& members,
                            const std::vector<Eigen::Isometry3d>& X_OL) {
  LinkDescription body = d.links[static_cast<std::size_t>(members.front())];
  if (members.size() == 1) return body;
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  for (int li : members) {
    const LinkDescription& L = d.links[static_cast<std::size_t>(li)];
    mass += L.mass;
    com += L.mass * (X_OL[static_cast<std::size_t>(li)] * L.X_LI.translation());
  }
  com /= mass;
  Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
  for (int li : members) {
    const LinkDescription& L = d.links[static_cast<std::size_t>(li)];
    const Eigen::Isometry3d X_OI = X_OL[static_cast<std::size_t>(li)] * L.X_LI;
    const Eigen::Vector3d r = X_OI.translation() - com;
    I += X_OI.linear() * L.inertia * X_OI.linear().transpose() +
         L.mass * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
  }
  body.mass = mass;
  body.X_LI = Eigen::Isometry3d::Identity();
  body.X_LI.translation() = com;
  body.inertia = I;
  return body;
}

void World::Impl::build_multibody(const RobotDescription& d) {
  const std::size_t n = d.links.size();
  // A link on a fixed joint rides on its parent's body when merged: Bullet's articulated-body
  // passes and every constraint row's response cost a pass over the bodies, not the links.
  owner.assign(n, 0);
  bullet_link.assign(n, -1);
  std::vector<Eigen::Isometry3d> X_OL(n, Eigen::Isometry3d::Identity());
  std::vector<std::vector<int>> members(n);
  int bodies = 0;
  for (std::size_t li = 1; li < n; ++li) {
    const JointDescription& j = d.joints[static_cast<std::size_t>(d.links[li].parent_joint)];
    const std::size_t parent = static_cast<std::size_t>(j.parent_link);
    if (params.contact.merge_fixed_links && j.kind == JointKind::Fixed && parent != 0) {
      owner[li] = owner[parent];
      X_OL[li] = X_OL[parent] * j.X_PJ;
    } else {
      owner[li] = static_cast<int>(li);
      bullet_link[li] = bodies++;
    }
    members[static_cast<std::size_t>(owner[li])].push_back(static_cast<int>(li));
    bullet_link[li] = bullet_link[static_cast<std::size_t>(owner[li])];
  }
  if (bodies < 1) throw InputError(d.source + ": the robot has no links below the root");
  robot = std::make_unique<btMultiBody>(bodies, 0.0, btVector3(0, 0, 0), /*fixedBase=*/true, /*canSleep=*/false);
  robot->setHasSelfCollision(false);
  robot->setLinearDamping(0.0);
  robot->setAngularDamping(0.0);
  X_CL.assign(n, Eigen::Isometry3d::Identity());

  std::vector<Eigen::Isometry3d> X_LC(n, Eigen::Isometry3d::Identity());
  // Parents come before their children, and an owner before the links it carries.
  for (std::size_t li = 1; li < n; ++li) {
    if (owner[li] == static_cast<int>(li))
      setup_link(d, merged_body(d, members[li], X_OL), li, X_LC);
    else
      X_CL[li] = X_CL[static_cast<std::size_t>(owner[li])] * X_OL[li];
  }
  robot->finalizeMultiDof();
  world.addMultiBody(robot.get());
}

/// Sets up description link li's Bullet link from `body` (the link, or the links it carries as
/// one); fills X_LC[li] and X_CL[li]. X_LC of the parent's owner must be filled already.
void World::Impl::setup_link(const RobotDescription& d, const LinkDescription& body, std::size_t li,
                             std::vector<Eigen::Isometry3d>& X_LC) {
  const JointDescription& j = d.joints[static_cast<std::size_t>(d.links[li].parent_joint)];
  Eigen::Vector3d moments;
  principal_frame(body, X_LC[li], moments);
  X_CL[li] = X_LC[li].inverse();
  // Parent COM frame P, child COM frame C, joint frame J (the child link frame at q = 0); the
  // parent's frame is its body's (X_CL of a link on its owner's body).
  const std::size_t parent = static_cast<std::size_t>(j.parent_link);
  const Eigen::Isometry3d X_PJ = X_CL[parent] * j.X_PJ;
  const Eigen::Isometry3d X_PC = X_PJ * X_LC[li];
  const Eigen::Quaterniond rot_parent_to_this(X_PC.linear().transpose());
  const btQuaternion q_pc(rot_parent_to_this.x(), rot_parent_to_this.y(), rot_parent_to_this.z(),
                          rot_parent_to_this.w());
  const Eigen::Matrix3d R_CL = X_LC[li].linear().transpose();
  const btVector3 pivot_in_parent = bt(Eigen::Vector3d(X_PJ.translation()));
  const btVector3 pivot_to_com = bt(Eigen::Vector3d(R_CL * X_LC[li].translation()));
  const btVector3 axis = bt(Eigen::Vector3d(R_CL * j.axis));
  const int i = bullet_link[li];
  const int up = bullet_link[parent];
  switch (j.kind) {
    case JointKind::Revolute:
      robot->setupRevolute(i, body.mass, bt(moments), up, q_pc, axis, pivot_in_parent, pivot_to_com, true);
      break;
    case JointKind::Prismatic:
      robot->setupPrismatic(i, body.mass, bt(moments), up, q_pc, axis, pivot_in_parent, pivot_to_com, true);
      break;
    case JointKind::Fixed:
      robot->setupFixed(i, body.mass, bt(moments), up, q_pc, pivot_in_parent, pivot_to_com);
      break;
  }
}

void World::Impl::add_motors_and_limits(const RobotDescription& d, const RobotModel& model) {
  for (int k = 0; k < kDof; ++k) {
    const JointDescription& j = dof_joint(d, model, k);
    const int link = bullet_link[static_cast<std::size_t>(j.child_link)];
    dof_link[static_cast<std::size_t>(k)] = link;
    auto limit = std::make_unique<btMultiBodyJointLimitConstraint>(robot.get(), link, j.lower, j.upper);
    auto motor = std::make_unique<JointVelocityMotor>(robot.get(), link, j.effort * physics_dt());
    // Its impulse's storage, which a step that applies its torque directly writes.
    motor->finalizeMultiDof();
    effort[static_cast<std::size_t>(k)] = j.effort;
    motors[static_cast<std::size_t>(k)] = motor.get();
    limits[static_cast<std::size_t>(k)] = limit.get();
    world.addMultiBodyConstraint(motor.get());
    constraints.push_back(std::move(limit));
    constraints.push_back(std::move(motor));
  }
}

void World::Impl::add_link_colliders(const RobotDescription& d) {
  // Every Bullet link gets a collider, even an empty one: Bullet assigns a multibody constraint to
  // a simulation island through its link's collider, and without one the joint's motor and limit
  // are silently never solved. A body carrying several links holds all their shapes.
  for (std::size_t o = 1; o < d.links.size(); ++o) {
    if (owner[o] != static_cast<int>(o)) continue;
    auto compound = std::make_unique<btCompoundShape>(params.contact.shape_tree);
    std::vector<int> links, link_surfaces;
    for (std::size_t li = o; li < d.links.size(); ++li) {
      if (owner[li] != static_cast<int>(o)) continue;
      const LinkDescription& link = d.links[li];
      int surface = 1;  // the world's links
      if (link.surface) {
        surface = static_cast<int>(surfaces.size());
        surfaces.push_back(*link.surface);
      }
      for (const Shape& s : link.collisions) {
        std::unique_ptr<btCollisionShape> child = make_collision_shape(s);
        child->setMargin(kMargin);
        compound->addChildShape(bt(X_CL[li] * s.X_LS), child.get());
        shapes.push_back(std::move(child));
        links.push_back(static_cast<int>(li));
        link_surfaces.push_back(surface);
      }
    }
    const int i = bullet_link[o];
    auto col = std::make_unique<btMultiBodyLinkCollider>(robot.get(), i);
    col->setCollisionShape(compound.get());
    col->setUserIndex(static_cast<int>(colliders.size()));
    world.addCollisionObject(col.get(), kGroupRobot, links.empty() ? 0 : kGroupBall);
    robot->getLink(i).m_collider = col.get();
    auto stand_in = std::make_unique<btMultiBody>(0, 0.0, btVector3(0, 0, 0), /*fixedBase=*/true, /*canSleep=*/false);
    stand_in->finalizeMultiDof();
    // Bullet's response to a row reads the base's rotation as its articulated-body pass cached it.
    btAlignedObjectArray<btScalar> aba_r;
    btAlignedObjectArray<btVector3> aba_v;
    btAlignedObjectArray<btMatrix3x3> aba_m;
    stand_in->computeAccelerationsArticulatedBodyAlgorithmMultiDof(params.dt, aba_r, aba_v, aba_m, false, false, false);
    stand_ins.push_back(std::move(stand_in));
    child_link.push_back(std::move(links));
    child_surface.push_back(std::move(link_surfaces));
    shapes.push_back(std::move(compound));
    colliders.push_back(std::move(col));
  }
}

std::size_t World::Impl::touched_child(const btPersistentManifold& man, const btManifoldPoint& pt,
                                       const btCollisionObject* col) const {
  // Bullet stamps a compound's contact points with the index of the child shape touched.
  const std::size_t n = child_link[static_cast<std::size_t>(col->getUserIndex())].size();
  const int child = man.getBody0() == col ? pt.m_index0 : pt.m_index1;
  return child >= 0 && static_cast<std::size_t>(child) < n ? static_cast<std::size_t>(child) : 0;
}

int World::Impl::touched_link(const btPersistentManifold& man, const btManifoldPoint& pt,
                              const btCollisionObject* col) const {
  return child_link[static_cast<std::size_t>(col->getUserIndex())][touched_child(man, pt, col)];
}

const SurfaceContact& World::Impl::surface_of(const btPersistentManifold& man, const btManifoldPoint& pt,
                                              const btCollisionObject* other) const {
  if (btMultiBodyLinkCollider::upcast(other) == nullptr) return surfaces[0];
  const std::vector<int>& of_child = child_surface[static_cast<std::size_t>(other->getUserIndex())];
  return surfaces[static_cast<std::size_t>(of_child[touched_child(man, pt, other)])];
}

void World::Impl::add_ball() {
  ball_shape = std::make_unique<btSphereShape>(params.ball.radius);
  ball_motion = std::make_unique<btDefaultMotionState>();
  // I = k m r^2; Bullet's sphere is solid (0.4), a thin shell is 2/3, a tennis ball in between.
  const double I = params.ball.inertia_factor * params.ball.mass * params.ball.radius * params.ball.radius;
  btRigidBody::btRigidBodyConstructionInfo info(params.ball.mass, ball_motion.get(), ball_shape.get(),
                                                btVector3(I, I, I));
  ball = std::make_unique<btRigidBody>(info);
  ball->setActivationState(DISABLE_DEACTIVATION);
  ball->setContactProcessingThreshold(params.contact.processing_threshold);
  // A safety net only: CCD engages when the ball moves over half its radius in a step, but it moves
  // 6-8 mm per step and would need about 71 mm to pass the cup wall, so at these speeds it never does.
  ball->setCcdMotionThreshold(0.5 * params.ball.radius);
  ball->setCcdSweptSphereRadius(0.9 * params.ball.radius);
  world.addRigidBody(ball.get(), kGroupBall, kGroupRobot | kGroupFloor);
}

void World::Impl::add_floor() {
  floor = std::make_unique<btCollisionObject>();
  floor->setCollisionShape(&floor_shape);
  floor->setUserIndex(-1);
  world.addCollisionObject(floor.get(), kGroupFloor, kGroupBall);
}

namespace {

/// Worlds in which an allocation failed part way through building them or through a step, kept as
/// they are: Bullet's structures are not exception-safe (its pair cache, grown half way, faults
/// when its world is torn down). Their memory stays reachable; a campaign ends at its first
/// failure, so there are few.
template <class Impl>
void keep_out_of_memory(std::unique_ptr<Impl> impl) noexcept {
  Impl* const held = impl.release();
  try {
    static auto* kept = new std::vector<const void*>;
    kept->push_back(held);
  } catch (const std::bad_alloc&) {
    // No room to list it either (World's destructor calls this, so nothing may escape): it is
    // still not torn down, only no longer reachable.
  }
}

}  // namespace

World::World(const RobotDescription& d, const RobotModel& model, const WorldParams& params)
    : impl_((install_bullet_allocator(), std::make_unique<Impl>())) {
  try {
    Impl& w = *impl_;
    params.validate();
    w.params = params;
    w.substeps = w.min_substeps = params.min_substeps();
    w.max_substeps = params.max_substeps();
    w.world.setGravity(btVector3(0, 0, -kGravity));
    w.world.getDispatchInfo().m_deterministicOverlappingPairs = true;
    w.world.getSolverInfo().m_erp2 = params.contact.erp2;
    w.world.getSolverInfo().m_numIterations = params.contact.solver_iterations;
    w.world.getSolverInfo().m_leastSquaresResidualThreshold = params.contact.solver_residual;
    w.world.before_solve = [&w] { return w.choose_motor_solve(w.apply_surfaces()); };
    w.world.after_held_solve = [&w] { return w.after_held_solve(); };
    if (params.contact.warm_start) {
      // Each step's solve starts from the last step's impulses (the motors hold much the same
      // torques from one step to the next), and stops as before at solver_residual.
      w.world.getSolverInfo().m_solverMode |= SOLVER_USE_ARTICULATED_WARMSTARTING;
      w.world.getSolverInfo().m_articulatedWarmstartingFactor = 1.0;
    }
    w.surfaces = {params.floor, params.links};
    // Bullet's results depend on the order in which objects join the world.
    w.build_multibody(d);
    w.world.robot = w.robot.get();
    w.link_omega.resize(w.robot->getNumLinks() + 1);
    w.link_vel.resize(w.robot->getNumLinks() + 1);
    w.add_motors_and_limits(d, model);
    w.id_qdd.resize(w.robot->getNumDofs());
    w.id_tau.resize(w.robot->getNumDofs());
    w.add_link_colliders(d);
    w.add_ball();
    w.add_floor();
    set_robot_state(model.q_start, JointVector::Zero());
    set_ball_state(Eigen::Vector3d(0, 0, -10), Eigen::Vector3d::Zero());
  } catch (const std::bad_alloc&) {
    keep_out_of_memory(std::move(impl_));
    throw;
  }
}

// Bullet's world, destroyed, cleans up after the objects still in it, and they are Impl's members
// destroyed before it. So they leave it first.
World::Impl::~Impl() {
  if (floor) world.removeCollisionObject(floor.get());
  if (ball) world.removeRigidBody(ball.get());
  for (auto& c : colliders) world.removeCollisionObject(c.get());
  for (auto& c : constraints) world.removeMultiBodyConstraint(c.get());
  if (robot) world.removeMultiBody(robot.get());
}

World::~World() {
  if (impl_ && impl_->out_of_memory) keep_out_of_memory(std::move(impl_));
}

void World::set_robot_state(const JointVector& q, const JointVector& qd) {
  Impl& w = *impl_;
  for (int k = 0; k < kDof; ++k) {
    w.robot->setJointPos(w.dof_link[static_cast<std::size_t>(k)], q[k]);
    w.robot->setJointVel(w.dof_link[static_cast<std::size_t>(k)], qd[k]);
  }
  w.update_transforms();
}

void World::set_ball_state(const Eigen::Vector3d& p, const Eigen::Vector3d& v, const Eigen::Vector3d& spin) {
  Impl& w = *impl_;
  btTransform T;
  T.setIdentity();
  T.setOrigin(bt(p));
  w.ball->setWorldTransform(T);
  w.ball_motion->setWorldTransform(T);
  // Bullet's semi-implicit Euler (v += g dt, then p += v dt) lags a parabola by g dt t / 2. Holding
  // the velocity half a step ahead (leapfrog) makes the positions at step times exactly ballistic.
  w.ball->setLinearVelocity(bt(Eigen::Vector3d(v + w.half_step_gravity())));
  w.ball->setAngularVelocity(bt(spin));
  w.ball->clearForces();
}

void World::command_velocities(const JointVector& qd) {
  for (std::size_t k = 0; k < kDof; ++k) {
    impl_->motor_command[k] = qd[static_cast<int>(k)];
    impl_->motors[k]->setVelocityTarget(qd[static_cast<int>(k)]);
  }
}

void World::set_motor_time_constants(const JointVector& tau) {
  for (std::size_t k = 0; k < kDof; ++k) {
    if (!(tau[static_cast<int>(k)] >= 0.0 && std::isfinite(tau[static_cast<int>(k)])))
      throw InputError("world: a motor's time constant must be finite and >= 0, got " + format_value(tau[static_cast<int>(k)]));
    impl_->motor_tau[k] = tau[static_cast<int>(k)];
  }
}

void World::Impl::update_limits() {
  for (std::size_t k = 0; k < kDof; ++k) {
    btMultiBodyJointLimitConstraint& c = *limits[k];
    // The same tests as Bullet's rows: a row at each bound the joint has reached or passed.
    const double q = robot->getJointPos(dof_link[k]);
    const bool at = q - c.getLowerBound() <= 0 || c.getUpperBound() - q <= 0;
    if (at == limit_in_world[k]) continue;
    if (at) world.addMultiBodyConstraint(&c);
    else world.removeMultiBodyConstraint(&c);
    limit_in_world[k] = at;
  }
}

/// A motor with a velocity loop closes 1 - exp(-h / tau) of the joint's velocity error in this
/// physics step, from the velocity the joint has now (however an impulse left it). The motor then
/// holds that step's target within its torque limit, so the free dynamics (gravity) do not sag
/// it: the loop's feedforward.
void World::Impl::lag_motor_targets() {
  const double h = physics_dt();
  for (std::size_t k = 0; k < kDof; ++k) {
    if (!(motor_tau[k] > 0.0)) continue;
    const double v = robot->getJointVel(dof_link[k]);
    motors[k]->setVelocityTarget(v + (1.0 - std::exp(-h / motor_tau[k])) * (motor_command[k] - v));
  }
}

/// The physics steps for the coming control step: min_substeps far from the robot; near it, as
/// many as keep the ball's approach to the shape it could touch within the penetration budget per
/// step. The approach is the relative speed along the shape's normal, each link's velocity taken
/// at the ball's centre: rolling in the cup needs no finer step, falling onto its bottom does.
int World::Impl::choose_substeps() {
  const btTransform& X_ball = ball->getWorldTransform();
  const btVector3 c = X_ball.getOrigin();
  const btVector3 v_ball = ball->getLinearVelocity();
  robot->compTreeLinkVelocities(&link_omega[0], &link_vel[0]);
  double approach = 0.0;
  const double ball_speed = v_ball.length();
  for (const auto& col : colliders) {
    if (col->getBroadphaseHandle() == nullptr || col->getBroadphaseHandle()->m_collisionFilterMask == 0) continue;
    // Out of reach even at the fastest the ball and the link could close (|v_ball| + |v_link| +
    // |w_link| times the distance to its centre): the exact test below would skip it too, and it
    // needs the link's velocity in the world, which costs a walk up the chain.
    const int i = col->m_link;
    const btScalar bound = ball_speed + link_vel[i + 1].length() +
                           link_omega[i + 1].length() * (c - robot->getLink(i).m_cachedWorldTransform.getOrigin()).length();
    if (!within(c, params.ball.radius + bound * (1.0 + 1e-9) * params.dt + params.contact.reach_margin,
                col->getBroadphaseHandle()->m_aabbMin, col->getBroadphaseHandle()->m_aabbMax))
      continue;
    const btVector3 v_rel = v_ball - point_velocity(*robot, link_omega, link_vel, col->m_link, c);
    const btScalar speed = v_rel.length();
    // No finer step from this link however the ball meets it, or out of its reach altogether.
    if (speed * params.dt <= params.contact.penetration_budget * min_substeps) continue;
    const btScalar reach = speed * params.dt + params.contact.reach_margin;
    if (!within(c, params.ball.radius + reach, col->getBroadphaseHandle()->m_aabbMin,
                col->getBroadphaseHandle()->m_aabbMax))
      continue;
    const auto& compound = static_cast<const btCompoundShape&>(*col->getCollisionShape());
    for (int k = 0; k < compound.getNumChildShapes(); ++k) {
      const btTransform X_child = col->getWorldTransform() * compound.getChildTransform(k);
      btVector3 lo, hi;
      compound.getChildShape(k)->getAabb(X_child, lo, hi);
      if (!within(c, params.ball.radius + reach, lo, hi)) continue;
      // The exact gap and normal, from the shape to the ball.
      btGjkPairDetector gjk(ball_shape.get(), static_cast<const btConvexShape*>(compound.getChildShape(k)), &gjk_simplex,
                            &gjk_epa);
      btGjkPairDetector::ClosestPointInput in;
      in.m_transformA = X_ball;
      in.m_transformB = X_child;
      btPointCollector out;
      gjk.getClosestPoints(in, out, nullptr);
      if (!out.m_hasResult || out.m_distance > reach) continue;
      approach = std::max(approach, static_cast<double>(-v_rel.dot(out.m_normalOnBInWorld)));
    }
  }
  // The floor (z = 0) as a link at rest.
  const double down = -v_ball.z();
  if (params.contact.step_near_floor && down * params.dt > params.contact.penetration_budget * min_substeps &&
      c.z() - params.ball.radius <= down * params.dt + params.contact.reach_margin)
    approach = std::max(approach, down);
  const double needed = std::ceil(approach * params.dt / params.contact.penetration_budget);
  return static_cast<int>(std::clamp(needed, static_cast<double>(min_substeps), static_cast<double>(max_substeps)));
}

/// Switches to n physics steps per control step: the motors' impulse bounds and the ball's
/// leapfrog offset follow the physics step.
void World::Impl::use_substeps(int n) {
  if (n == substeps) return;
  const double h_old = physics_dt();
  substeps = n;
  const double h = physics_dt();
  for (std::size_t k = 0; k < motors.size(); ++k) motors[k]->setMaxAppliedImpulse(effort[k] * h);
  ball->setLinearVelocity(ball->getLinearVelocity() + btVector3(0, 0, 0.5 * kGravity * (h - h_old)));
}

/// Each contact point of the ball takes its surface's pair: the restitution at the point's normal
/// approach speed, and the friction. Links' velocities are found only when the ball touches one.
/// The fastest approach of the ball's contact points on a link (-inf: it has none).
double World::Impl::apply_surfaces() {
  const btVector3 v_ball = ball->getLinearVelocity();
  closing.clear();
  bool have_link_velocities = false;
  double fastest_on_link = -INFINITY;
  const int n = dispatcher.getNumManifolds();
  for (int m = 0; m < n; ++m) {
    btPersistentManifold* man = dispatcher.getManifoldByIndexInternal(m);
    const bool ball_first = man->getBody0() == ball.get();
    if (!ball_first && man->getBody1() != ball.get()) continue;
    const btCollisionObject* other = ball_first ? man->getBody1() : man->getBody0();
    const auto* link = btMultiBodyLinkCollider::upcast(other);
    for (int p = 0; p < man->getNumContacts(); ++p) {
      btManifoldPoint& pt = man->getContactPoint(p);
      const SurfaceContact& s = surface_of(*man, pt, other);
      btVector3 v_other(0, 0, 0);
      if (link != nullptr) {
        if (!have_link_velocities) robot->compTreeLinkVelocities(&link_omega[0], &link_vel[0]);
        have_link_velocities = true;
        v_other = point_velocity(*robot, link_omega, link_vel, link->m_link,
                                 ball_first ? pt.getPositionWorldOnB() : pt.getPositionWorldOnA());
      }
      // The normal points from body 1 to body 0.
      const double approach = (ball_first ? -1.0 : 1.0) * (v_ball - v_other).dot(pt.m_normalWorldOnB);
      closing.emplace_back(&pt, approach);
      if (link != nullptr) fastest_on_link = std::max(fastest_on_link, approach);
      pt.m_combinedRestitution = s.restitution_at(std::max(approach, 0.0));
      pt.m_combinedFriction = s.friction;
      pt.m_combinedRollingFriction = 0.0;
      pt.m_combinedSpinningFriction = 0.0;
    }
  }
  return fastest_on_link;
}

MotorSolve World::Impl::choose_motor_solve(double approach) {
  const bool touched = approach > -INFINITY;
  // At rest on a link (closing no faster than Bullet's restitution threshold, below which it
  // bounces not at all) the ball's contact needs a small part of any joint's effort.
  const bool resting = approach <= world.getSolverInfo().m_restitutionVelocityThreshold;
  bool direct = params.contact.direct_motors && resting &&
                std::none_of(limit_in_world.begin(), limit_in_world.end(), [](bool at) { return at; });
  const double h = physics_dt();
  if (direct) {
    for (std::size_t k = 0; k < kDof; ++k) {
      const int dof = robot->getLink(dof_link[k]).m_dofOffset;
      id_qdd[dof] = (motors[k]->velocityTarget() - robot->getJointVel(dof_link[k])) / h;
    }
    joint_torques(*robot, &id_qdd[0], &id_tau[0], id_scratch);
    for (std::size_t k = 0; k < kDof && direct; ++k)
      direct = std::abs(id_tau[robot->getLink(dof_link[k]).m_dofOffset]) * h <= motors[k]->getMaxAppliedImpulse();
  }
  for (JointVelocityMotor* m : motors) m->as_rows = !direct;
  if (!direct) return MotorSolve::Rows;
  if (touched) {
    hold_ball();
    return MotorSolve::Held;
  }
  // What the step's articulated-body pass would do with these torques: the joints at their
  // targets (a test checks the pass lands there), the link frames at the joints' positions.
  for (std::size_t k = 0; k < kDof; ++k) {
    motors[k]->internalSetAppliedImpulse(0, id_tau[robot->getLink(dof_link[k]).m_dofOffset] * h);
    robot->setJointVel(dof_link[k], motors[k]->velocityTarget());
  }
  ++direct_steps;
  if (!kinematics_current) forward_kinematics();
  return MotorSolve::Direct;
}

void World::Impl::hold_ball() {
  held_v = ball->getLinearVelocity();
  held_w = ball->getAngularVelocity();
  held_X = ball->getWorldTransform();
  for (std::size_t k = 0; k < kDof; ++k) {
    held_qd[k] = robot->getJointVel(dof_link[k]);
    robot->setJointVel(dof_link[k], motors[k]->velocityTarget());
  }
  if (!kinematics_current) forward_kinematics();
  robot->compTreeLinkVelocities(&link_omega[0], &link_vel[0]);
  held_points.clear();
  standing_in.clear();
  const int n = dispatcher.getNumManifolds();
  for (int m = 0; m < n; ++m) {
    btPersistentManifold* man = dispatcher.getManifoldByIndexInternal(m);
    if (man->getBody0() != ball.get() && man->getBody1() != ball.get()) continue;
    for (int p = 0; p < man->getNumContacts(); ++p) {
      btManifoldPoint& pt = man->getContactPoint(p);
      held_points.push_back({&pt, pt.m_appliedImpulse, pt.m_appliedImpulseLateral1, pt.m_appliedImpulseLateral2,
                             pt.m_prevRHS, pt.m_lateralFrictionDir1, pt.m_lateralFrictionDir2, pt.m_contactPointFlags});
    }
    auto* col = const_cast<btMultiBodyLinkCollider*>(
        btMultiBodyLinkCollider::upcast(man->getBody0() == ball.get() ? man->getBody1() : man->getBody0()));
    if (col == nullptr || col->m_multiBody != robot.get()) continue;
    const int i = col->m_link;
    btMultiBody& stand_in = *stand_ins[static_cast<std::size_t>(col->getUserIndex())];
    stand_in.setBaseWorldTransform(robot->getLink(i).m_cachedWorldTransform);
    stand_in.setBaseVel(robot->localDirToWorld(i, link_vel[i + 1]));
    stand_in.setBaseOmega(robot->localDirToWorld(i, link_omega[i + 1]));
    col->m_multiBody = &stand_in;
    col->m_link = -1;
    standing_in.emplace_back(col, i);
  }
}

bool World::Impl::after_held_solve() {
  for (const auto& [col, link] : standing_in) {
    col->m_multiBody = robot.get();
    col->m_link = link;
  }
  // The motors' torques: the arm's own (joint_torques, before the solve) less the loads of the
  // ball's push on the links, from its contact points' normal and friction impulses.
  const double h = physics_dt();
  const int n = dispatcher.getNumManifolds();
  for (int m = 0; m < n; ++m) {
    const btPersistentManifold* man = dispatcher.getManifoldByIndexInternal(m);
    const bool link_first = man->getBody1() == ball.get();
    if (!link_first && man->getBody0() != ball.get()) continue;
    const auto* col = btMultiBodyLinkCollider::upcast(link_first ? man->getBody0() : man->getBody1());
    if (col == nullptr) continue;
    for (int p = 0; p < man->getNumContacts(); ++p) {
      const btManifoldPoint& pt = man->getContactPoint(p);
      // The normal points from body 1 to body 0, and each impulse pushes body 0 along its direction.
      const btVector3 push = (link_first ? 1.0 : -1.0) / h *
                             (pt.m_normalWorldOnB * pt.m_appliedImpulse + pt.m_lateralFrictionDir1 * pt.m_appliedImpulseLateral1 +
                              pt.m_lateralFrictionDir2 * pt.m_appliedImpulseLateral2);
      add_point_force(*robot, col->m_link, link_first ? pt.getPositionWorldOnA() : pt.getPositionWorldOnB(), -push,
                      &id_tau[0]);
    }
  }
  bool held = true;
  for (std::size_t k = 0; k < kDof && held; ++k)
    held = std::abs(id_tau[robot->getLink(dof_link[k]).m_dofOffset]) * h <= motors[k]->getMaxAppliedImpulse();
  if (held) {
    for (std::size_t k = 0; k < kDof; ++k)
      motors[k]->internalSetAppliedImpulse(0, id_tau[robot->getLink(dof_link[k]).m_dofOffset] * h);
    ++direct_steps;
    return true;
  }
  // Past an effort: the step as it was before the solve, for rows.
  ball->setLinearVelocity(held_v);
  ball->setAngularVelocity(held_w);
  ball->setWorldTransform(held_X);
  for (const PointState& s : held_points) {
    s.pt->m_appliedImpulse = s.impulse;
    s.pt->m_appliedImpulseLateral1 = s.lateral1;
    s.pt->m_appliedImpulseLateral2 = s.lateral2;
    s.pt->m_prevRHS = s.prev_rhs;
    s.pt->m_lateralFrictionDir1 = s.dir1;
    s.pt->m_lateralFrictionDir2 = s.dir2;
    s.pt->m_contactPointFlags = s.flags;
  }
  for (std::size_t k = 0; k < kDof; ++k) {
    robot->setJointVel(dof_link[k], held_qd[k]);
    motors[k]->as_rows = true;
  }
  return false;
}

BallContacts World::Impl::physics_step_contacts(double t) {
  BallContacts found;
  const int n = dispatcher.getNumManifolds();
  for (int m = 0; m < n; ++m) {
    const btPersistentManifold* man = dispatcher.getManifoldByIndexInternal(m);
    const btCollisionObject* a = man->getBody0();
    const btCollisionObject* b = man->getBody1();
    if (a != ball.get() && b != ball.get()) continue;
    const btCollisionObject* other = a == ball.get() ? b : a;
    const bool robot_link = other != floor.get();
    bool touching = false, pushed = false;
    int link = -1;
    for (int p = 0; p < man->getNumContacts(); ++p) {
      const btManifoldPoint& pt = man->getContactPoint(p);
      const bool touches = pt.getDistance() <= 1e-4;
      touching = touching || touches;
      pushed = pushed || pt.getAppliedImpulse() > 0.0;
      double& deepest = robot_link ? found.penetration : found.floor_penetration;
      deepest = std::max(deepest, -static_cast<double>(pt.getDistance()));
      if (touches && robot_link && link < 0) link = touched_link(*man, pt, other);
      // A bounce: the solver pushed at a point the ball closed on faster than Bullet's
      // restitution threshold.
      const auto seen = std::find_if(closing.begin(), closing.end(), [&](const auto& c) { return c.first == &pt; });
      const double speed = seen != closing.end() ? seen->second : 0.0;
      if (pt.getAppliedImpulse() > 0.0 && speed > world.getSolverInfo().m_restitutionVelocityThreshold) {
        BallImpact impact;
        impact.t = t;
        impact.link = robot_link ? touched_link(*man, pt, other) : -1;
        const SurfaceContact& s = surface_of(*man, pt, other);
        impact.surface = s.material;
        impact.speed = speed;
        impact.impulse = pt.getAppliedImpulse();
        impact.restitution = s.restitution_at(speed);
        impact.point = eig(man->getBody0() == ball.get() ? pt.getPositionWorldOnB() : pt.getPositionWorldOnA());
        found.impacts.push_back(std::move(impact));
      }
    }
    if (pushed && robot_link) found.robot_impulse = true;
    if (!touching) continue;
    if (!robot_link) {
      found.floor = true;
    } else {
      found.robot = true;
      found.robot_link = link;
    }
  }
  return found;
}

void World::step() {
  Impl& w = *impl_;
  if (w.max_substeps > w.min_substeps) w.use_substeps(w.choose_substeps());
  w.contacts = BallContacts{};
  const double h = w.physics_dt();
  const bool lagging = std::any_of(w.motor_tau.begin(), w.motor_tau.end(), [](double tau) { return tau > 0.0; });
  for (int i = 0; i < w.substeps; ++i) {
    if (lagging) w.lag_motor_targets();
    // Bullet clears applied forces after every step.
    if (w.params.ball.drag) {
      const btVector3 v = bt(ball_velocity());
      const double k = w.params.ball.drag_per_speed_sq() * w.params.ball.mass;
      w.ball->applyCentralForce(-k * v.length() * v);
    }
    if (w.params.ball.magnus) {
      const BallParams& b = w.params.ball;
      const double c = b.lift_slope * 0.5 * b.air_density * kPi * b.radius * b.radius * b.radius;
      w.ball->applyCentralForce(c * w.ball->getAngularVelocity().cross(bt(ball_velocity())));
    }
    w.update_limits();
    try {
      w.world.stepSimulation(h, 0, h);
    } catch (const std::bad_alloc&) {
      w.out_of_memory = true;
      throw;
    }
    w.kinematics_current = false;
    const BallContacts c = w.physics_step_contacts(static_cast<double>(w.steps) * w.params.dt + (i + 1) * h);
    w.contacts.floor = w.contacts.floor || c.floor;
    w.contacts.robot_impulse = w.contacts.robot_impulse || c.robot_impulse;
    w.contacts.penetration = std::max(w.contacts.penetration, c.penetration);
    w.contacts.floor_penetration = std::max(w.contacts.floor_penetration, c.floor_penetration);
    w.contacts.impacts.insert(w.contacts.impacts.end(), c.impacts.begin(), c.impacts.end());
    if (c.robot) {
      w.contacts.robot = true;
      w.contacts.robot_link = c.robot_link;
    }
    if (w.physics_step_observer) w.physics_step_observer(c);
    for (std::size_t k = 0; k < w.motors.size(); ++k)
      w.peak_effort[static_cast<int>(k)] =
          std::max(i == 0 ? 0.0 : w.peak_effort[static_cast<int>(k)], std::abs(w.motors[k]->getAppliedImpulse(0)) / h);
  }
  ++w.steps;
  w.forward_kinematics();
}

int World::last_substeps() const { return impl_->substeps; }

long World::direct_motor_steps() const { return impl_->direct_steps; }

JointVector World::last_peak_efforts() const { return impl_->peak_effort; }

bool World::last_step_at_effort_limit() const {
  const Impl& w = *impl_;
  // A row's impulse is clamped at its bound, and a direct step keeps within it, so a motor at its
  // limit applied the bound itself, up to the rounding of impulse / h.
  for (std::size_t k = 0; k < w.motors.size(); ++k)
    if (w.effort[k] > 0.0 && w.peak_effort[static_cast<int>(k)] >= w.effort[k] * (1.0 - 1e-9)) return true;
  return false;
}

void World::set_physics_step_observer(std::function<void(const BallContacts&)> observer) {
  impl_->physics_step_observer = std::move(observer);
}

Eigen::Vector3d World::link_point_velocity(int link, const Eigen::Vector3d& p_W) const {
  const Impl& w = *impl_;
  const int i = w.bullet_link[static_cast<std::size_t>(link)];
  if (i < 0) return Eigen::Vector3d::Zero();
  const int n = w.robot->getNumLinks();
  btAlignedObjectArray<btVector3> omega, vel;
  omega.resize(n + 1);
  vel.resize(n + 1);
  w.robot->compTreeLinkVelocities(&omega[0], &vel[0]);
  return eig(point_velocity(*w.robot, omega, vel, i, bt(p_W)));
}

double World::time() const { return static_cast<double>(impl_->steps) * impl_->params.dt; }

JointVector World::joint_positions() const {
  JointVector q;
  for (int k = 0; k < kDof; ++k) q[k] = impl_->robot->getJointPos(impl_->dof_link[static_cast<std::size_t>(k)]);
  return q;
}

JointVector World::joint_velocities() const {
  JointVector qd;
  for (int k = 0; k < kDof; ++k) qd[k] = impl_->robot->getJointVel(impl_->dof_link[static_cast<std::size_t>(k)]);
  return qd;
}

Eigen::Vector3d World::ball_position() const { return eig(impl_->ball->getWorldTransform().getOrigin()); }
Eigen::Vector3d World::ball_velocity() const {
  return eig(impl_->ball->getLinearVelocity()) - impl_->half_step_gravity();
}

Eigen::Vector3d World::ball_spin() const { return eig(impl_->ball->getAngularVelocity()); }

BallContacts World::ball_contacts() const { return impl_->contacts; }

Eigen::Isometry3d World::link_frame(int link) const {
  const Impl& w = *impl_;
  const int i = w.bullet_link[static_cast<std::size_t>(link)];
  if (i < 0) return Eigen::Isometry3d::Identity();
  const btTransform& T = w.robot->getLink(i).m_cachedWorldTransform;
  return eig(T) * w.X_CL[static_cast<std::size_t>(link)];
}

bool World::state_finite() const {
  const Impl& w = *impl_;
  for (int k = 0; k < kDof; ++k) {
    const int l = w.dof_link[static_cast<std::size_t>(k)];
    if (!std::isfinite(w.robot->getJointPos(l)) || !std::isfinite(w.robot->getJointVel(l))) return false;
  }
  return ball_position().allFinite() && ball_velocity().allFinite();
}

std::string physics_engine_version() {
  return "bullet " + std::to_string(btGetVersion()) + (sizeof(btScalar) == 8 ? " double" : " float");
}

}  // namespace catchsim
