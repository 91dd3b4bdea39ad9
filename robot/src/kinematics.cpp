#include "catchsim/robot/kinematics.hpp"

#include <cmath>
#include <limits>

namespace catchsim {
namespace {

constexpr double kAlpha[6] = {kPi / 2, 0.0, 0.0, kPi / 2, -kPi / 2, 0.0};

/// The twists' cosines and sines, and DH frame 0's half turn about z, worked out once: every FK
/// computed them again, 7 of its 14 sine-cosine pairs.
struct DhConstants {
  double cos_alpha[6], sin_alpha[6];
  Eigen::Matrix3d half_turn;
  DhConstants() : half_turn(Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitZ()).toRotationMatrix()) {
    for (int i = 0; i < 6; ++i) {
      cos_alpha[i] = std::cos(kAlpha[i]);
      sin_alpha[i] = std::sin(kAlpha[i]);
    }
  }
};

const DhConstants& dh_constants() {
  static const DhConstants c;
  return c;
}

/// Standard DH link transform Rz(theta) Tz(d) Tx(a) Rx(alpha), theta and alpha given by their
/// cosines and sines.
Eigen::Isometry3d dh_link(double ct, double st, double d, double a, double ca, double sa) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() << ct, -st * ca, st * sa,
                st, ct * ca, -ct * sa,
                0.0, sa, ca;
  X.translation() << a * ct, a * st, d;
  return X;
}

/// The arm frame's and DH frame 0's rotations in the world for the last yaw_BA asked, per thread:
/// the base only translates, so every FK and catch-space test built the same two from an angle-axis.
struct YawRotations {
  double yaw = std::numeric_limits<double>::quiet_NaN();
  Eigen::Matrix3d R_WA, R_WD0;
};

const YawRotations& yaw_rotations(double yaw) {
  thread_local YawRotations r;
  if (!(r.yaw == yaw)) {
    r.R_WA = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    r.R_WD0 = r.R_WA * dh_constants().half_turn;
    r.yaw = yaw;
  }
  return r;
}

/// A frame at the arm mount of a base at (x_b, y_b), turned by R in the world.
Eigen::Isometry3d at_arm_mount(const RobotModel& model, double x_b, double y_b, const Eigen::Matrix3d& R) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x_b, y_b, 0.0) + model.p_BA;
  X.linear() = R;
  return X;
}

}  // namespace

Eigen::Isometry3d arm_in_world(const RobotModel& model, double x_b, double y_b) {
  return at_arm_mount(model, x_b, y_b, yaw_rotations(model.yaw_BA).R_WA);
}

Eigen::Isometry3d dh0_in_world(const RobotModel& model, double x_b, double y_b) {
  return at_arm_mount(model, x_b, y_b, yaw_rotations(model.yaw_BA).R_WD0);
}

namespace {

ArmSinCos arm_sin_cos(const JointVector& q) {
  ArmSinCos arm;
  for (int i = 0; i < kArmDof; ++i) {
    arm.sin[i] = std::sin(q[i]);
    arm.cos[i] = std::cos(q[i]);
  }
  return arm;
}

}  // namespace

std::array<Eigen::Isometry3d, 7> dh_frames_in_world(const RobotModel& model, const JointVector& q) {
  return dh_frames_in_world(model, q[kBaseX], q[kBaseY], arm_sin_cos(q));
}

std::array<Eigen::Isometry3d, 7> dh_frames_in_world(const RobotModel& model, double x_b, double y_b,
                                                    const ArmSinCos& arm) {
  const double d[6] = {model.dh.d1, 0.0, 0.0, model.dh.d4, model.dh.d5, model.dh.d6};
  const double a[6] = {0.0, model.dh.a2, model.dh.a3, 0.0, 0.0, 0.0};
  std::array<Eigen::Isometry3d, 7> X;
  X[0] = dh0_in_world(model, x_b, y_b);
  const DhConstants& c = dh_constants();
  for (int i = 0; i < 6; ++i)
    X[i + 1] = X[i] * dh_link(arm.cos[i], arm.sin[i], d[i], a[i], c.cos_alpha[i], c.sin_alpha[i]);
  return X;
}

EndEffector forward_kinematics(const RobotModel& model, const JointVector& q, EndEffectorJacobian* J) {
  return forward_kinematics(model, q[kBaseX], q[kBaseY], arm_sin_cos(q), J);
}

EndEffector forward_kinematics(const RobotModel& model, double x_b, double y_b, const ArmSinCos& arm,
                               EndEffectorJacobian* J) {
  const auto X = dh_frames_in_world(model, x_b, y_b, arm);
  EndEffector ee;
  ee.n_W = X[6].linear().col(2);
  ee.p_WE = X[6].translation() + model.tool_offset * ee.n_W;
  if (J != nullptr) {
    for (int i = 0; i < kArmDof; ++i) {
      const Eigen::Vector3d z = X[i].linear().col(2);
      J->J_p.col(i) = z.cross(ee.p_WE - X[i].translation());
      J->J_n.col(i) = z.cross(ee.n_W);
    }
    J->J_p.col(kBaseX) = Eigen::Vector3d::UnitX();
    J->J_p.col(kBaseY) = Eigen::Vector3d::UnitY();
    J->J_n.col(kBaseX).setZero();
    J->J_n.col(kBaseY).setZero();
  }
  return ee;
}

Eigen::Vector3d catch_point_in_arm(const RobotModel& model, const Eigen::Vector3d& p_WE, double x_b,
                                   double y_b) {
  return arm_in_world(model, x_b, y_b).inverse() * p_WE;
}

bool in_catch_space(const RobotModel& model, const Eigen::Vector3d& p_WE, double x_b, double y_b) {
  const Eigen::Vector3d p_AE = catch_point_in_arm(model, p_WE, x_b, y_b);
  const CatchSpace& c = model.catch_space;
  return p_AE.x() * p_AE.x() + p_AE.y() * p_AE.y() <= c.radius * c.radius && p_AE.z() >= 0.0 &&
         p_AE.z() <= c.height;
}

}  // namespace catchsim
