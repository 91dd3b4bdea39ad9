#include "catchsim/robot/ik.hpp"

#include "catchsim/robot/kinematics.hpp"
#include "catchsim/robot/ur_ik_core.hpp"

#include <cmath>

namespace catchsim {

const char* to_string(IkStatus status) {
  switch (status) {
    case IkStatus::Ok: return "ok";
    case IkStatus::Unreachable: return "unreachable";
    case IkStatus::Singular: return "singular";
    case IkStatus::OutOfLimits: return "out_of_limits";
    case IkStatus::InvalidInput: return "invalid_input";
  }
  return "unknown";
}

bool wrap_into_limits(double& q, const JointLimits& limits) {
  constexpr double kTwoPi = 6.283185307179586476925;
  if (q >= limits.q_min && q <= limits.q_max) return true;  // the common case, and exact
  if (!std::isfinite(q)) return false;
  double w = std::remainder(q, kTwoPi);
  if (w < limits.q_min) w += kTwoPi;
  if (w > limits.q_max) w -= kTwoPi;
  if (w < limits.q_min || w > limits.q_max) return false;
  q = w;
  return true;
}

namespace detail {

UrIkGeometry make_ik_geometry(const RobotModel& model) {
  UrIkGeometry g{};
  g.d1 = model.dh.d1;
  g.a2 = model.dh.a2;
  g.a3 = model.dh.a3;
  g.d4 = model.dh.d4;
  g.d5 = model.dh.d5;
  g.d6_tool = model.dh.d6 + model.tool_offset;
  const double planar = std::abs(model.dh.a2) + std::abs(model.dh.a3) + model.dh.d5;
  // Slightly generous so that rounding never rejects a pose at the edge of the workspace.
  g.reach_sq = (planar * planar + model.dh.d4 * model.dh.d4) * (1.0 + 1e-9);
  return g;
}

}  // namespace detail

namespace {

/// Keeps every branch whose angles can be wrapped into the joint limits.
struct CollectInLimits {
  const RobotModel& model;
  IkSolutions& out;
  int geometric = 0;
  bool precheck(int, double, double) { return true; }
  bool joint(int, double) { return true; }
  void solution(ArmVector q) {
    ++geometric;
    for (int i = 0; i < kArmDof; ++i)
      if (!wrap_into_limits(q[i], model.limits(i))) return;
    out.q[static_cast<std::size_t>(out.count++)] = q;
  }
};

}  // namespace

IkSolutions solve_ik(const RobotModel& model, const IkTarget& target, double q6) {
  IkSolutions out;
  const double norm = target.n_W.norm();
  if (!target.p_WE.allFinite() || !target.n_W.allFinite() || !std::isfinite(target.x_b) ||
      !std::isfinite(target.y_b) || !std::isfinite(q6) || !(norm > 1e-12)) {
    out.status = IkStatus::InvalidInput;
    return out;
  }
  const Eigen::Isometry3d X_D0W = dh0_in_world(model, target.x_b, target.y_b).inverse();
  const Eigen::Vector3d p = X_D0W * target.p_WE;
  const Eigen::Vector3d n = X_D0W.linear() * (target.n_W / norm);
  const detail::UrIkGeometry g = detail::make_ik_geometry(model);
  CollectInLimits collect{model, out};
  const detail::IkEnumeration e = detail::enumerate_ik(g, p, n, q6, collect);
  if (out.count > 0) out.status = IkStatus::Ok;
  else if (collect.geometric > 0) out.status = IkStatus::OutOfLimits;
  else if (e.wrist_reachable && !e.regular) out.status = IkStatus::Singular;
  else out.status = IkStatus::Unreachable;
  return out;
}

IkSolutions solve_ik(const RobotModel& model, const IkTarget& target) {
  return solve_ik(model, target, model.q6_fixed);
}

}  // namespace catchsim
