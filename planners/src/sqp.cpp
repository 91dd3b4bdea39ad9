#include "catchsim/planners/sqp.hpp"

#include "catchsim/robot/kinematics.hpp"

#include <nlopt.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <new>

namespace catchsim {

void SqpParams::fields(fields::Archive& a) {
  a.number("t_init", t_init, fields::positive());
  a.number("t_cap", t_cap, fields::positive());
  a.integer("max_evals", max_evals, 1, 1000000000);
  a.number("max_time_ms", max_time_ms, fields::non_negative());
  a.number("position_tol", position_tol, fields::positive());
  a.number("normal_tol_deg", normal_tol, fields::positive(), fields::Need::Required, kPi / 180.0);
  a.number("xtol_rel", xtol_rel, fields::positive());
  a.number("ftol_rel", ftol_rel, fields::positive());
  a.number("time_scale", time_scale, fields::positive());
  a.enumeration("approach", approach, {{"cone", Approach::Cone}, {"equalities", Approach::Equalities}});
  matching.fields(a);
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
constexpr unsigned kMaxEq = 5;
constexpr unsigned kIneq = 2 * kDof + 4;
constexpr double kMinCatchTime = 1e-3;

/// Everything the objective and constraints need at one point x = (q_f, t_f), computed once per x.
struct Evaluation {
  Evaluation(const RobotModel& m, const CatchProblem& p, const SqpParams& params)
      : model(m), problem(p), approach(params.approach),
        cos_cone(params.approach == Approach::Cone ? std::cos(0.99 * params.normal_tol) : 0.5),
        cone_scale(1.0 / std::sqrt(1.0 - cos_cone * cos_cone)) {}
  const RobotModel& model;
  const CatchProblem& problem;
  Approach approach;
  double cos_cone;  ///< the inequality n . (-v_hat) >= cos_cone
  /// 1 / sin of the cone's half-angle: on its boundary the cosine's gradient is only sin(angle)
  /// long, so unscaled its multiplier grows ~60 times and the merit function stalls the polish.
  double cone_scale;
  /// SLSQP works in y = scale * x, so that the cost's Hessian is a multiple of the identity, its
  /// first Hessian estimate.
  double scale[kVars] = {};
  double x[kVars] = {};
  bool valid = false;
  int evaluations = 0;

  EndEffector ee;
  EndEffectorJacobian J;
  Eigen::Vector3d b_p, b_v, v_hat, dv_hat;  ///< the ball at t, its direction and d/dt of it
  /// Approach::Equalities: e1, e2 span the plane normal to the ball's velocity at t, e1 = z x v /
  /// |z x v| (horizontal), e2 = v_hat x e1; with their time derivatives, for a parabola with any a0.
  Eigen::Vector3d e1, de1, e2, de2;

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
    if (approach == Approach::Equalities) update_normal_basis(acc);
  }

  void update_normal_basis(const Eigen::Vector3d& acc) {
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
  const bool normal = ev.approach == Approach::Equalities;
  if (normal) {
    h[3] = ev.ee.n_W.dot(ev.e1);
    h[4] = ev.ee.n_W.dot(ev.e2);
  }
  if (grad == nullptr) return;
  for (int r = 0; r < 3; ++r) {
    for (int j = 0; j < kDof; ++j) grad[r * kVars + j] = ev.J.J_p(r, j);
    grad[r * kVars + kDof] = -ev.b_v[r];
  }
  if (!normal) return;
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
  // The opening towards the ball: the cone, or (with the equalities, n = +-v_hat) n = -v_hat.
  c[k + 3] = (ev.ee.n_W.dot(ev.v_hat) + ev.cos_cone) * ev.cone_scale;
  if (grad != nullptr) {
    for (int j = 0; j < kArmDof; ++j) {
      const Eigen::Vector3d dp_A = X_AW.linear() * ev.J.J_p.col(j);
      grad[k * kVars + j] = 2.0 * (p_A.x() * dp_A.x() + p_A.y() * dp_A.y());
      grad[(k + 1) * kVars + j] = -dp_A.z();
      grad[(k + 2) * kVars + j] = dp_A.z();
    }
    for (int j = 0; j < kDof; ++j) grad[(k + 3) * kVars + j] = ev.J.J_n.col(j).dot(ev.v_hat) * ev.cone_scale;
    grad[(k + 3) * kVars + kDof] = ev.ee.n_W.dot(ev.dv_hat) * ev.cone_scale;
  }
}

void unscale(const Evaluation& ev, const double* y, double* x) {
  for (unsigned j = 0; j < kVars; ++j) x[j] = y[j] / ev.scale[j];
}

void scale_gradient(const Evaluation& ev, unsigned m, double* grad) {
  if (grad == nullptr) return;
  for (unsigned r = 0; r < m; ++r)
    for (unsigned j = 0; j < kVars; ++j) grad[r * kVars + j] /= ev.scale[j];
}

double scaled_objective(unsigned n, const double* y, double* grad, void* data) {
  const auto& ev = *static_cast<const Evaluation*>(data);
  double x[kVars];
  unscale(ev, y, x);
  const double f = objective(n, x, grad, data);
  scale_gradient(ev, 1, grad);
  return f;
}

void scaled_equalities(unsigned m, double* h, unsigned n, const double* y, double* grad, void* data) {
  const auto& ev = *static_cast<const Evaluation*>(data);
  double x[kVars];
  unscale(ev, y, x);
  equalities(m, h, n, x, grad, data);
  scale_gradient(ev, m, grad);
}

void scaled_inequalities(unsigned m, double* c, unsigned n, const double* y, double* grad, void* data) {
  const auto& ev = *static_cast<const Evaluation*>(data);
  double x[kVars];
  unscale(ev, y, x);
  inequalities(m, c, n, x, grad, data);
  scale_gradient(ev, m, grad);
}

struct OptDeleter {
  void operator()(nlopt_opt o) const { nlopt_destroy(o); }
};

/// NLopt reports running out of memory as a result; the trial's callers expect std::bad_alloc,
/// and a plan that failed for want of memory instead would make a trial's record depend on it.
void memory_checked(nlopt_result r) {
  if (r == NLOPT_OUT_OF_MEMORY) throw std::bad_alloc();
}

/// The variables' bounds: joint limits, and t_f in [kMinCatchTime, horizon]. Returns false when no
/// catch time is left before the ball is lost.
bool catch_bounds(const RobotModel& model, const SqpParams& params, const CatchProblem& problem, double* lb,
                  double* ub) {
  const double horizon = catch_horizon(problem, params.t_cap);
  if (!std::isfinite(horizon) || horizon < kMinCatchTime) return false;
  for (int i = 0; i < kDof; ++i) {
    lb[i] = model.limits(i).q_min;
    ub[i] = model.limits(i).q_max;
  }
  lb[kDof] = kMinCatchTime;
  ub[kDof] = horizon;
  return true;
}

/// The answer of an optimiser at x, which may end a hair outside an active bound: projected onto
/// the limits and the ramp reach, then accepted only if the shared checks accept it.
PlanResult finish(const RobotModel& model, const SqpParams& params, const CatchProblem& problem, const double* x,
                  int evaluations) {
  PlanResult result;
  result.stats.evaluations = evaluations;
  JointVector q_f = Eigen::Map<const JointVector>(x);
  const double t_f = x[kDof];
  for (int i = 0; i < kDof; ++i) {
    const ReachInterval r = reach_interval(problem.q0[i], problem.qd0[i], t_f, model.limits(i));
    if (r.lo <= r.hi) q_f[i] = std::clamp(q_f[i], r.lo, r.hi);
    q_f[i] = std::clamp(q_f[i], model.limits(i).q_min, model.limits(i).q_max);
  }
  const CatchVerification check = verify_catch(model, problem, q_f, t_f, params.position_tol, params.normal_tol);
  if (!q_f.allFinite() || !check.ok || !check_feasibility(model, problem, q_f, t_f).ok()) {
    result.status = PlanStatus::NotConverged;
    return result;
  }
  result.status = PlanStatus::Success;
  result.q_f = q_f;
  result.t_f = t_f;
  result.cost = catch_cost(problem, q_f);
  return result;
}

}  // namespace

PlanResult slsqp_catch(const RobotModel& model, const SqpParams& params, const CatchProblem& problem,
                       const JointVector& q_init, double t_init, int max_evals) {
  PlanResult result;
  result.status = PlanStatus::NoSolution;
  double lb[kVars], ub[kVars], x[kVars];
  if (!catch_bounds(model, params, problem, lb, ub)) return result;

  Evaluation ev(model, problem, params);
  const CostWeights& w = problem.weights;
  const double base_scale = w.arm > 0.0 && w.base > 0.0 ? std::sqrt(w.base / w.arm) : 1.0;
  std::unique_ptr<nlopt_opt_s, OptDeleter> opt(nlopt_create(NLOPT_LD_SLSQP, kVars));
  if (!opt) throw std::bad_alloc();
  for (int i = 0; i < kDof; ++i) {
    ev.scale[i] = i < kArmDof ? 1.0 : base_scale;
    x[i] = std::clamp(q_init[i], lb[i], ub[i]);
  }
  ev.scale[kDof] = params.time_scale;
  x[kDof] = std::clamp(t_init, lb[kDof], ub[kDof]);
  for (unsigned j = 0; j < kVars; ++j) {
    lb[j] *= ev.scale[j];
    ub[j] *= ev.scale[j];
    x[j] *= ev.scale[j];
  }
  const unsigned n_eq = params.approach == Approach::Equalities ? kMaxEq : 3;
  double eq_tol[kMaxEq], ineq_tol[kIneq];
  std::fill(eq_tol, eq_tol + kMaxEq, 1e-9);
  std::fill(ineq_tol, ineq_tol + kIneq, 1e-9);
  nlopt_set_lower_bounds(opt.get(), lb);
  nlopt_set_upper_bounds(opt.get(), ub);
  nlopt_set_min_objective(opt.get(), scaled_objective, &ev);
  memory_checked(nlopt_add_equality_mconstraint(opt.get(), n_eq, scaled_equalities, &ev, eq_tol));
  memory_checked(nlopt_add_inequality_mconstraint(opt.get(), kIneq, scaled_inequalities, &ev, ineq_tol));
  nlopt_set_xtol_rel(opt.get(), params.xtol_rel);
  nlopt_set_ftol_rel(opt.get(), params.ftol_rel);
  nlopt_set_maxeval(opt.get(), max_evals);
  if (params.max_time_ms > 0.0) nlopt_set_maxtime(opt.get(), params.max_time_ms * 1e-3);
  double f = 0.0;
  memory_checked(nlopt_optimize(opt.get(), x, &f));
  unscale(ev, x, x);
  return finish(model, params, problem, x, ev.evaluations);
}

namespace {

constexpr int kEqRows = 3;
constexpr int kIneqRows = static_cast<int>(kIneq) + 2 * static_cast<int>(kVars);  ///< with the bounds
constexpr int kMaxRows = kEqRows + kIneqRows;
using Vec = Eigen::Matrix<double, kVars, 1>;
using Mat = Eigen::Matrix<double, kVars, kVars>;
using RowVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxRows, 1>;
using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor, kMaxRows, kVars>;
using SquareMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxRows, kMaxRows>;

/// f, the position equalities and every inequality (the NLopt problem's, then the bounds) at x.
struct Point {
  Vec x, grad_f;
  double f = 0.0;
  double h[kEqRows];
  double g[kIneqRows];
  double Jh[kEqRows * kVars];
  double Jg[kIneqRows * kVars];
};

void evaluate(Evaluation& ev, const double* lb, const double* ub, Point& p) {
  p.f = objective(kVars, p.x.data(), p.grad_f.data(), &ev);
  equalities(kEqRows, p.h, kVars, p.x.data(), p.Jh, &ev);
  inequalities(kIneq, p.g, kVars, p.x.data(), p.Jg, &ev);
  std::fill(p.Jg + kIneq * kVars, p.Jg + kIneqRows * kVars, 0.0);
  for (unsigned j = 0; j < kVars; ++j) {
    const unsigned lo = kIneq + 2 * j, hi = lo + 1;
    p.g[lo] = lb[j] - p.x[j];
    p.Jg[lo * kVars + j] = -1.0;
    p.g[hi] = p.x[j] - ub[j];
    p.Jg[hi * kVars + j] = 1.0;
  }
}

/// B = L L' for the BFGS matrix, by hand: at 9 x 9 Eigen's LLT took 2,000 instructions, and its
/// triangular solves of A' went through its general blocked kernel.
struct Cholesky {
  double L[kVars][kVars];

  /// False unless B is positive definite to rounding (a pivot not above 0, or NaN).
  bool compute(const Mat& B) {
    for (int j = 0; j < static_cast<int>(kVars); ++j) {
      double d = B(j, j);
      for (int k = 0; k < j; ++k) d -= L[j][k] * L[j][k];
      if (!(d > 0.0)) return false;
      L[j][j] = std::sqrt(d);
      for (int i = j + 1; i < static_cast<int>(kVars); ++i) {
        double x = B(i, j);
        for (int k = 0; k < j; ++k) x -= L[i][k] * L[j][k];
        L[i][j] = x / L[j][j];
      }
    }
    return true;
  }
  /// x <- L^-1 x
  template <class V>
  void solve_lower(V&& x) const {
    for (int i = 0; i < static_cast<int>(kVars); ++i) {
      double v = x[i];
      for (int k = 0; k < i; ++k) v -= L[i][k] * x[k];
      x[i] = v / L[i][i];
    }
  }
  /// x <- L'^-1 x
  template <class V>
  void solve_upper(V&& x) const {
    for (int i = static_cast<int>(kVars) - 1; i >= 0; --i) {
      double v = x[i];
      for (int k = i + 1; k < static_cast<int>(kVars); ++k) v -= L[k][i] * x[k];
      x[i] = v / L[i][i];
    }
  }
};

using ColMat = Eigen::Matrix<double, kVars, Eigen::Dynamic, 0, kVars, kMaxRows>;

/// Z = L^-1 A', column by column.
ColMat lower_solve_transposed(const Cholesky& B, const RowMat& A) {
  ColMat Z = A.transpose();
  for (Eigen::Index c = 0; c < Z.cols(); ++c) B.solve_lower(Z.col(c));
  return Z;
}

double violation(const Point& p) {
  double v = 0.0;
  for (double h : p.h) v += std::abs(h);
  for (double g : p.g) v += std::max(0.0, g);
  return v;
}

/// The step of the QP min 1/2 d'Bd + grad_f'd subject to the linearised equalities and the
/// inequalities of a working set, found by a few primal active-set moves from the constraints
/// active or violated at x. Returns false when the working set is degenerate.
bool qp_step(const Point& p, const Cholesky& B, Vec& d, RowVec& lambda, std::array<bool, kIneqRows>& working,
             int& rows) {
  for (int j = 0; j < kIneqRows; ++j) working[static_cast<std::size_t>(j)] = p.g[j] > -1e-9;
  // With B = L L', Z = L^-1 A' gives A B^-1 A' = Z'Z and B^-1 (g + A' lambda) = L'^-1 (L^-1 g + Z lambda):
  // one triangular solve of A' per move rather than B's two.
  Vec zg = p.grad_f;
  B.solve_lower(zg);
  for (int move = 0; move < 12; ++move) {
    RowMat A(kMaxRows, kVars);
    RowVec r(kMaxRows);
    int k = 0;
    std::array<int, kMaxRows> row_of{};
    for (int i = 0; i < kEqRows; ++i, ++k) {
      A.row(k) = Eigen::Map<const Vec>(p.Jh + i * kVars).transpose();
      r[k] = p.h[i];
      row_of[static_cast<std::size_t>(k)] = -1;
    }
    for (int j = 0; j < kIneqRows; ++j)
      if (working[static_cast<std::size_t>(j)]) {
        A.row(k) = Eigen::Map<const Vec>(p.Jg + j * kVars).transpose();
        r[k] = p.g[j];
        row_of[static_cast<std::size_t>(k)] = j;
        ++k;
      }
    A.conservativeResize(k, kVars);
    r.conservativeResize(k);
    const ColMat Z = lower_solve_transposed(B, A);
    const SquareMat S = Z.transpose() * Z;
    const Eigen::LDLT<SquareMat> ldlt(S);
    if (ldlt.info() != Eigen::Success) return false;
    lambda = ldlt.solve(r - Z.transpose() * zg);
    if (!lambda.allFinite()) return false;
    d = zg + Z * lambda;
    B.solve_upper(d);
    d = -d;
    rows = k;
    // A working inequality that pulls the wrong way leaves; else the most violated one joins.
    int worst = -1;
    double most_negative = -1e-12;
    for (int i = kEqRows; i < k; ++i)
      if (lambda[i] < most_negative && p.g[row_of[static_cast<std::size_t>(i)]] <= 0.0) {
        most_negative = lambda[i];
        worst = row_of[static_cast<std::size_t>(i)];
      }
    if (worst >= 0) {
      working[static_cast<std::size_t>(worst)] = false;
      continue;
    }
    int join = -1;
    double most_violated = 1e-10;
    for (int j = 0; j < kIneqRows; ++j) {
      if (working[static_cast<std::size_t>(j)]) continue;
      const double lin = p.g[j] + Eigen::Map<const Vec>(p.Jg + j * kVars).dot(d);
      if (lin > most_violated) {
        most_violated = lin;
        join = j;
      }
    }
    if (join < 0) return true;
    working[static_cast<std::size_t>(join)] = true;
  }
  return true;
}

/// The least-B-norm correction that brings the equalities and working inequalities, as evaluated
/// at `trial`, back to zero to first order (a second-order correction against the Maratos effect:
/// near the solution the merit function refuses full steps that are in fact good).
bool second_order_correction(const Point& at, const Point& trial, const Cholesky& B,
                             const std::array<bool, kIneqRows>& working, Vec& correction) {
  RowMat A(kMaxRows, kVars);
  RowVec c(kMaxRows);
  int k = 0;
  for (int i = 0; i < kEqRows; ++i, ++k) {
    A.row(k) = Eigen::Map<const Vec>(at.Jh + i * kVars).transpose();
    c[k] = trial.h[i];
  }
  for (int j = 0; j < kIneqRows; ++j)
    if (working[static_cast<std::size_t>(j)]) {
      A.row(k) = Eigen::Map<const Vec>(at.Jg + j * kVars).transpose();
      c[k] = trial.g[j];
      ++k;
    }
  A.conservativeResize(k, kVars);
  c.conservativeResize(k);
  // As in qp_step: Z = L^-1 A', so A B^-1 A' = Z'Z and the correction is -L'^-1 Z (Z'Z)^-1 c.
  const ColMat Z = lower_solve_transposed(B, A);
  const Eigen::LDLT<SquareMat> ldlt(SquareMat(Z.transpose() * Z));
  if (ldlt.info() != Eigen::Success) return false;
  correction = Z * ldlt.solve(c);
  B.solve_upper(correction);
  correction = -correction;
  return correction.allFinite();
}

/// grad f + J' lambda over the equalities and the working inequalities.
Vec lagrangian_gradient(const Point& p, const RowVec& lambda, const std::array<bool, kIneqRows>& working) {
  Vec g = p.grad_f;
  int k = 0;
  for (int i = 0; i < kEqRows; ++i, ++k) g += lambda[k] * Eigen::Map<const Vec>(p.Jh + i * kVars);
  for (int j = 0; j < kIneqRows; ++j)
    if (working[static_cast<std::size_t>(j)]) g += lambda[k++] * Eigen::Map<const Vec>(p.Jg + j * kVars);
  return g;
}

}  // namespace

PlanResult polish_catch(const RobotModel& model, const SqpParams& params, const CatchProblem& problem,
                        const JointVector& q_init, double t_init, int max_iterations) {
  PlanResult result;
  result.status = PlanStatus::NoSolution;
  double lb[kVars], ub[kVars];
  if (!catch_bounds(model, params, problem, lb, ub)) return result;
  Evaluation ev(model, problem, params);
  Point cur, next;
  for (int i = 0; i < kDof; ++i) cur.x[i] = q_init[i];
  cur.x[kDof] = t_init;
  evaluate(ev, lb, ub, cur);
  // The cost's own Hessian to start; BFGS adds the constraints' curvature as it goes.
  Mat B = Mat::Zero();
  const CostWeights& w = problem.weights;
  for (int i = 0; i < kDof; ++i) B(i, i) = std::max(2.0 * (i < kArmDof ? w.arm : w.base), 1e-3);
  B(kDof, kDof) = 2.0;
  std::array<bool, kIneqRows> working{};
  for (int it = 0; it < max_iterations; ++it) {
    Cholesky llt;
    if (!llt.compute(B)) break;
    Vec d;
    RowVec lambda;
    int rows = 0;
    if (!qp_step(cur, llt, d, lambda, working, rows)) break;
    if (d.cwiseAbs().maxCoeff() < 1e-10 && violation(cur) < 1e-10) break;
    // The l1 penalty just above the multipliers, from this step's; with the cone's row scaled they
    // stay O(1-10).
    const double mu = 1.5 * lambda.cwiseAbs().maxCoeff() + 1e-3;
    const double merit = cur.f + mu * violation(cur);
    double alpha = 1.0;
    next.x = cur.x + d;
    evaluate(ev, lb, ub, next);
    bool accepted = next.f + mu * violation(next) < merit;
    Vec correction;
    if (!accepted && second_order_correction(cur, next, llt, working, correction)) {
      next.x = cur.x + d + correction;
      evaluate(ev, lb, ub, next);
      accepted = next.f + mu * violation(next) < merit;
    }
    for (int halving = 1; !accepted && halving < 10; ++halving) {
      alpha *= 0.5;
      next.x = cur.x + alpha * d;
      evaluate(ev, lb, ub, next);
      accepted = next.f + mu * violation(next) < merit;
    }
    if (!accepted) {
      break;
    }
    // Damped BFGS (Powell) on the Lagrangian, with this iteration's multipliers.
    const Vec s_step = next.x - cur.x;
    Vec y = lagrangian_gradient(next, lambda, working) - lagrangian_gradient(cur, lambda, working);
    const Vec Bs = B * s_step;
    const double sBs = s_step.dot(Bs), sy = s_step.dot(y);
    if (sBs > 1e-300) {
      if (sy < 0.2 * sBs) {
        const double theta = 0.8 * sBs / (sBs - sy);
        y = theta * y + (1.0 - theta) * Bs;
      }
      B += y * y.transpose() / s_step.dot(y) - Bs * Bs.transpose() / sBs;
    }
    std::swap(cur, next);
  }
  return finish(model, params, problem, cur.x.data(), ev.evaluations);
}

PlanResult SqpPlanner::solve(const CatchProblem& problem) {
  PlanResult r = slsqp_catch(model_, params_, problem, problem.q0, params_.t_init, params_.max_evals);
  apply_matching(model_, problem, params_.matching, r);
  return r;
}

}  // namespace catchsim
