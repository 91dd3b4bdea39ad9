#include "catchsim/planners/sqp.hpp"

#include "catchsim/robot/kinematics.hpp"

#include <nlopt.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

namespace catchsim {

void SqpParams::fields(fields::Archive& a) {
  a.number("t_init", t_init, fields::positive());
  a.number("t_cap", t_cap, fields::positive());
  a.integer("max_evals", max_evals, 1, 1000000000);
  a.number("max_time_ms", max_time_ms, fields::non_negative());
  a.number("position_tol", position_tol, fields::positive());
  a.number("normal_tol_deg", normal_tol, fields::positive(), fields::Need::Required, kPi / 180.0);
}

void SqpParams::validate() const { fields::validate(fields::of(*this), "sqp"); }

SqpPlanner::SqpPlanner(const RobotModel& model, const SqpParams& params)
    : model_(model), params_(params) {
  params_.validate();
}

std::string SqpPlanner::name() const {
  return planner_name("SQP", {}, fields::of(params_), fields::of(SqpParams::defaults(model_)));
}

namespace {

constexpr unsigned kVars = kDof + 1;
constexpr unsigned kEq = 5;
constexpr unsigned kIneq = 2 * kDof + 4;
constexpr double kMinCatchTime = 1e-3;

/// Everything the objective and constraints need at one point x = (q_f, t_f), computed once per x.
struct Evaluation {
  Evaluation(const RobotModel& m, const CatchProblem& p) : model(m), problem(p) {}
  const RobotModel& model;
  const CatchProblem& problem;
  double x[kVars] = {};
  bool valid = false;
  int evaluations = 0;

  EndEffector ee;
  EndEffectorJacobian J;
  /// e1, e2 span the plane normal to the ball's velocity at t: e1 = z x v / |z x v| (horizontal),
  /// e2 = v_hat x e1; with their time derivatives, for a parabola with any a0 (a fitted one drifts).
  Eigen::Vector3d b_p, b_v, v_hat, dv_hat, e1, de1, e2, de2;

  void update(const double* xs) {
    if (valid && std::equal(xs, xs + kVars, x)) return;
    std::copy(xs, xs + kVars, x);
    valid = true;
    JointVector q = Eigen::Map<const JointVector>(xs);
    const double t = xs[kDof];
    ee = forward_kinematics(model, q, &J);
    b_p = problem.ball.position(t);
    b_v = problem.ball.velocity(t);
    const double speed = std::max(b_v.norm(), 1e-12);
    v_hat = b_v / speed;
    const Eigen::Vector3d acc = problem.ball.acceleration();
    dv_hat = (acc - v_hat * v_hat.dot(acc)) / speed;
    const Eigen::Vector3d w(-b_v.y(), b_v.x(), 0.0);
    const double w_norm = w.norm();
    if (w_norm > 1e-9) {
      e1 = w / w_norm;
      const Eigen::Vector3d dw(-acc.y(), acc.x(), 0.0);
      de1 = (dw - e1 * e1.dot(dw)) / w_norm;
    } else {  // a vertical drop: any horizontal direction is normal to it
      e1 = Eigen::Vector3d::UnitX();
      de1.setZero();
    }
    e2 = v_hat.cross(e1);
    de2 = dv_hat.cross(e1) + v_hat.cross(de1);
  }
};

double objective(unsigned, const double* x, double* grad, void* data) {
  auto& ev = *static_cast<Evaluation*>(data);
  ++ev.evaluations;
  const JointVector q = Eigen::Map<const JointVector>(x);
  const CatchProblem& p = ev.problem;
  if (grad != nullptr) {
    for (int i = 0; i < kDof; ++i)
      grad[i] = 2.0 * (i < kArmDof ? p.weights.arm : p.weights.base) * (q[i] - p.q0[i]);
    grad[kDof] = 0.0;
  }
  return catch_cost(p, q);
}

void equalities(unsigned, double* h, unsigned, const double* x, double* grad, void* data) {
  auto& ev = *static_cast<Evaluation*>(data);
  ev.update(x);
  const Eigen::Vector3d dp = ev.ee.p_WE - ev.b_p;
  for (int r = 0; r < 3; ++r) h[r] = dp[r];
  h[3] = ev.ee.n_W.dot(ev.e1);
  h[4] = ev.ee.n_W.dot(ev.e2);
  if (grad == nullptr) return;
  for (int r = 0; r < 3; ++r) {
    for (int j = 0; j < kDof; ++j) grad[r * kVars + j] = ev.J.J_p(r, j);
    grad[r * kVars + kDof] = -ev.b_v[r];
  }
  for (int j = 0; j < kDof; ++j) {
    grad[3 * kVars + j] = ev.J.J_n.col(j).dot(ev.e1);
    grad[4 * kVars + j] = ev.J.J_n.col(j).dot(ev.e2);
  }
  grad[3 * kVars + kDof] = ev.ee.n_W.dot(ev.de1);
  grad[4 * kVars + kDof] = ev.ee.n_W.dot(ev.de2);
}

void inequalities(unsigned, double* c, unsigned, const double* x, double* grad, void* data) {
  auto& ev = *static_cast<Evaluation*>(data);
  ev.update(x);
  const CatchProblem& p = ev.problem;
  const double t = x[kDof];
  if (grad != nullptr) std::fill(grad, grad + kIneq * kVars, 0.0);
  // Eqn 6 through the ramp's reach: q_f <= hi(t), lo(t) <= q_f; d hi/dt is the cruise velocity.
  for (int i = 0; i < kDof; ++i) {
    const JointLimits& lim = ev.model.limits(i);
    const ReachInterval reach = reach_interval(p.q0[i], p.qd0[i], t, lim);
    c[2 * i] = x[i] - reach.hi;
    c[2 * i + 1] = reach.lo - x[i];
    if (grad != nullptr) {
      grad[(2 * i) * kVars + i] = 1.0;
      grad[(2 * i) * kVars + kDof] = -reach.v_hi;
      grad[(2 * i + 1) * kVars + i] = -1.0;
      grad[(2 * i + 1) * kVars + kDof] = reach.v_lo;
    }
  }
  // Eqn 7 in the arm frame; the catch point moves with the base, so only arm joints enter.
  const Eigen::Isometry3d X_AW = arm_in_world(ev.model, x[kBaseX], x[kBaseY]).inverse();
  const Eigen::Vector3d p_A = X_AW * ev.ee.p_WE;
  const CatchSpace& space = ev.model.catch_space;
  const unsigned k = 2 * kDof;
  c[k] = p_A.x() * p_A.x() + p_A.y() * p_A.y() - space.radius * space.radius;
  c[k + 1] = -p_A.z();
  c[k + 2] = p_A.z() - space.height;
  // Opening towards the ball: with the equalities, n = +-v_hat; this picks n = -v_hat.
  c[k + 3] = ev.ee.n_W.dot(ev.v_hat) + 0.5;
  if (grad != nullptr) {
    for (int j = 0; j < kArmDof; ++j) {
      const Eigen::Vector3d dp_A = X_AW.linear() * ev.J.J_p.col(j);
      grad[k * kVars + j] = 2.0 * (p_A.x() * dp_A.x() + p_A.y() * dp_A.y());
      grad[(k + 1) * kVars + j] = -dp_A.z();
      grad[(k + 2) * kVars + j] = dp_A.z();
    }
    for (int j = 0; j < kDof; ++j) grad[(k + 3) * kVars + j] = ev.J.J_n.col(j).dot(ev.v_hat);
    grad[(k + 3) * kVars + kDof] = ev.ee.n_W.dot(ev.dv_hat);
  }
}

struct OptDeleter {
  void operator()(nlopt_opt o) const { nlopt_destroy(o); }
};

}  // namespace

PlanResult SqpPlanner::solve(const CatchProblem& problem) {
  PlanResult result;
  result.status = PlanStatus::NoSolution;
  const double horizon = catch_horizon(problem, params_.t_cap);
  if (!std::isfinite(horizon) || horizon < kMinCatchTime) return result;

  Evaluation ev(model_, problem);

  std::unique_ptr<nlopt_opt_s, OptDeleter> opt(nlopt_create(NLOPT_LD_SLSQP, kVars));
  double lb[kVars], ub[kVars], x[kVars];
  for (int i = 0; i < kDof; ++i) {
    lb[i] = model_.limits(i).q_min;
    ub[i] = model_.limits(i).q_max;
    x[i] = std::clamp(problem.q0[i], lb[i], ub[i]);
  }
  lb[kDof] = kMinCatchTime;
  ub[kDof] = horizon;
  x[kDof] = std::clamp(params_.t_init, lb[kDof], ub[kDof]);
  const double eq_tol[kEq] = {1e-9, 1e-9, 1e-9, 1e-9, 1e-9};
  double ineq_tol[kIneq];
  std::fill(ineq_tol, ineq_tol + kIneq, 1e-9);
  nlopt_set_lower_bounds(opt.get(), lb);
  nlopt_set_upper_bounds(opt.get(), ub);
  nlopt_set_min_objective(opt.get(), objective, &ev);
  nlopt_add_equality_mconstraint(opt.get(), kEq, equalities, &ev, eq_tol);
  nlopt_add_inequality_mconstraint(opt.get(), kIneq, inequalities, &ev, ineq_tol);
  nlopt_set_xtol_rel(opt.get(), 1e-10);
  nlopt_set_ftol_rel(opt.get(), 1e-12);
  nlopt_set_maxeval(opt.get(), params_.max_evals);
  if (params_.max_time_ms > 0.0) nlopt_set_maxtime(opt.get(), params_.max_time_ms * 1e-3);
  double f = 0.0;
  nlopt_optimize(opt.get(), x, &f);
  result.stats.evaluations = ev.evaluations;

  // SLSQP may end a hair outside an active bound: project onto the limits and the ramp reach, then
  // accept only what the shared checks accept.
  JointVector q_f = Eigen::Map<const JointVector>(x);
  const double t_f = x[kDof];
  for (int i = 0; i < kDof; ++i) {
    const ReachInterval r = reach_interval(problem.q0[i], problem.qd0[i], t_f, model_.limits(i));
    if (r.lo <= r.hi) q_f[i] = std::clamp(q_f[i], r.lo, r.hi);
    q_f[i] = std::clamp(q_f[i], model_.limits(i).q_min, model_.limits(i).q_max);
  }
  const CatchVerification check =
      verify_catch(model_, problem, q_f, t_f, params_.position_tol, params_.normal_tol);
  if (!q_f.allFinite() || !check.ok || !check_feasibility(model_, problem, q_f, t_f).ok()) {
    result.status = PlanStatus::NotConverged;
    return result;
  }
  result.status = PlanStatus::Success;
  result.q_f = q_f;
  result.t_f = t_f;
  result.cost = catch_cost(problem, q_f);
  return result;
}

}  // namespace catchsim
