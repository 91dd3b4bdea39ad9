// A plain SLSQP, written the way anyone would first write one (numeric gradients, the approach
// axis as one inequality), as the floor catchsim's planners must reach on hard throws (issue 16).

#include "catchsim/planners/planner.hpp"
#include "catchsim/planners/sqp.hpp"
#include "catchsim/robot/kinematics.hpp"
#include "test_support.hpp"

#include <nlopt.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

namespace catchsim {
namespace {

using testing::robot;

constexpr unsigned kVars = kDof + 1;
constexpr unsigned kIneq = 2 * kDof + 4;

struct OracleData {
  const RobotModel* model;
  const CatchProblem* problem;
};

/// Central differences of any m-valued function of x, into NLopt's row-major gradient.
void central_differences(unsigned m, const double* x, double* grad,
                         const std::function<void(const double*, double*)>& f) {
  double xp[kVars], xm[kVars], fp[kIneq], fm[kIneq];
  for (unsigned j = 0; j < kVars; ++j) {
    std::copy(x, x + kVars, xp);
    std::copy(x, x + kVars, xm);
    const double h = 1e-6 * std::max(1.0, std::abs(x[j]));
    xp[j] += h;
    xm[j] -= h;
    f(xp, fp);
    f(xm, fm);
    for (unsigned r = 0; r < m; ++r) grad[r * kVars + j] = (fp[r] - fm[r]) / (2.0 * h);
  }
}

void position_residual(const OracleData& d, const double* x, double* h) {
  const JointVector q = Eigen::Map<const JointVector>(x);
  const Eigen::Vector3d dp = forward_kinematics(*d.model, q).p_WE - d.problem->ball.position(x[kDof]);
  for (int r = 0; r < 3; ++r) h[r] = dp[r];
}

void constraint_values(const OracleData& d, const double* x, double* c) {
  const RobotModel& m = *d.model;
  const CatchProblem& p = *d.problem;
  const JointVector q = Eigen::Map<const JointVector>(x);
  const double t = x[kDof];
  for (int i = 0; i < kDof; ++i) {
    const ReachInterval r = reach_interval(p.q0[i], p.qd0[i], t, m.limits(i));
    c[2 * i] = q[i] - r.hi;
    c[2 * i + 1] = r.lo - q[i];
  }
  const EndEffector ee = forward_kinematics(m, q);
  const Eigen::Vector3d p_A = arm_in_world(m, q[kBaseX], q[kBaseY]).inverse() * ee.p_WE;
  const unsigned k = 2 * kDof;
  c[k] = p_A.x() * p_A.x() + p_A.y() * p_A.y() - m.catch_space.radius * m.catch_space.radius;
  c[k + 1] = -p_A.z();
  c[k + 2] = p_A.z() - m.catch_space.height;
  const Eigen::Vector3d v = p.ball.velocity(t);
  // 0.99 deg: a hair inside the 1 deg verify_catch accepts, so that SLSQP's tolerance cannot tip it over.
  c[k + 3] = std::cos(0.99 * kPi / 180.0) + ee.n_W.dot(v) / std::max(v.norm(), 1e-12);
}

double objective(unsigned, const double* x, double* grad, void* data) {
  const auto& d = *static_cast<const OracleData*>(data);
  const auto f = [&](const double* xs) { return catch_cost(*d.problem, Eigen::Map<const JointVector>(xs)); };
  if (grad != nullptr)
    central_differences(1, x, grad, [&](const double* xs, double* out) { out[0] = f(xs); });
  return f(x);
}

void equalities(unsigned m, double* h, unsigned, const double* x, double* grad, void* data) {
  const auto& d = *static_cast<const OracleData*>(data);
  position_residual(d, x, h);
  if (grad != nullptr) central_differences(m, x, grad, [&](const double* xs, double* out) { position_residual(d, xs, out); });
}

void inequalities(unsigned m, double* c, unsigned, const double* x, double* grad, void* data) {
  const auto& d = *static_cast<const OracleData*>(data);
  constraint_values(d, x, c);
  if (grad != nullptr) central_differences(m, x, grad, [&](const double* xs, double* out) { constraint_values(d, xs, out); });
}

/// True when the plain SLSQP finds a catch that the shared verification accepts.
bool plain_slsqp_catches(const CatchProblem& p, double* cost) {
  const RobotModel& m = robot();
  const double horizon = catch_horizon(p, 1.0);
  if (!std::isfinite(horizon) || horizon < 1e-3) return false;
  OracleData data{&m, &p};
  nlopt_opt opt = nlopt_create(NLOPT_LD_SLSQP, kVars);
  double lb[kVars], ub[kVars], x[kVars];
  for (int i = 0; i < kDof; ++i) {
    lb[i] = m.limits(i).q_min;
    ub[i] = m.limits(i).q_max;
    x[i] = std::clamp(p.q0[i], lb[i], ub[i]);
  }
  lb[kDof] = 1e-3;
  ub[kDof] = horizon;
  x[kDof] = std::clamp(0.5, lb[kDof], ub[kDof]);
  const double eq_tol[3] = {1e-6, 1e-6, 1e-6};
  double ineq_tol[kIneq];
  std::fill(ineq_tol, ineq_tol + kIneq, 1e-6);
  nlopt_set_lower_bounds(opt, lb);
  nlopt_set_upper_bounds(opt, ub);
  nlopt_set_min_objective(opt, objective, &data);
  nlopt_add_equality_mconstraint(opt, 3, equalities, &data, eq_tol);
  nlopt_add_inequality_mconstraint(opt, kIneq, inequalities, &data, ineq_tol);
  nlopt_set_xtol_rel(opt, 1e-8);
  nlopt_set_maxeval(opt, 500);
  double f = 0.0;
  nlopt_optimize(opt, x, &f);
  nlopt_destroy(opt);
  JointVector q = Eigen::Map<const JointVector>(x);
  const double t = x[kDof];
  for (int i = 0; i < kDof; ++i) {
    const ReachInterval r = reach_interval(p.q0[i], p.qd0[i], t, m.limits(i));
    if (r.lo <= r.hi) q[i] = std::clamp(q[i], r.lo, r.hi);
    q[i] = std::clamp(q[i], m.limits(i).q_min, m.limits(i).q_max);
  }
  if (!verify_catch(m, p, q, t).ok || !check_feasibility(m, p, q, t).ok()) return false;
  *cost = catch_cost(p, q);
  return true;
}

// The benchmark's own set (seed 1), so the counts here are the README's rows on their first throws.
TEST(HardPlanning, SqpAndTheHybridCatchAtLeastWhatAPlainSlsqpCatches) {
  const int n = testing::scaled(600);
  auto sqp = make_planner("sqp", robot());
  auto hybrid = make_planner("ds+sqp", robot());
  auto ds = make_planner("ds(0.05,0.05,0.05)", robot());
  int oracle = 0, by_sqp = 0, by_hybrid = 0, by_either = 0, both = 0;
  double cost_sqp = 0.0, cost_hybrid = 0.0;
  for (int i = 0; i < n; ++i) {
    const CatchProblem p = testing::hard_planning_problem(static_cast<std::uint64_t>(i));
    double c = 0.0;
    oracle += plain_slsqp_catches(p, &c);
    const PlanResult s = sqp->plan(p), h = hybrid->plan(p), d = ds->plan(p);
    const bool s_ok = s.status == PlanStatus::Success, h_ok = h.status == PlanStatus::Success;
    by_sqp += s_ok;
    by_hybrid += h_ok;
    by_either += s_ok || d.status == PlanStatus::Success;
    if (h_ok) {
      EXPECT_TRUE(verify_catch(robot(), p, h.q_f, h.t_f).ok) << "throw " << i;
    }
    // The hybrid runs SLSQP itself whenever its grid has no catch, so it misses nothing either catches.
    EXPECT_TRUE(h_ok || (!s_ok && d.status != PlanStatus::Success)) << "throw " << i;
    if (s_ok && h_ok) {
      ++both;
      cost_sqp += s.cost;
      cost_hybrid += h.cost;
    }
  }
  std::printf("hard_planning, %d throws: plain SLSQP %d, SQP %d, DS+SQP %d, DS or SQP %d; cost where SQP and "
              "DS+SQP both catch (%d): %.6f and %.6f\n",
              n, oracle, by_sqp, by_hybrid, by_either, both, cost_sqp / both, cost_hybrid / both);
  EXPECT_GT(oracle, n / 2);
  EXPECT_GE(by_sqp, oracle);
  EXPECT_GE(by_hybrid, by_either);
  EXPECT_LE(cost_hybrid, cost_sqp * (1.0 + 1e-6));
}

TEST(Table1, TheHybridIsNoDearerThanSqpAtEqualFeasibility) {
  // On Table I throws both reach the same optima. SQP's raw answers end up to NLopt's 1e-9
  // tolerance outside its 0.99 deg cone, which makes them ~3e-10 cheaper on the mean than DS+SQP's.
  // So each is first polished onto its constraints by the hybrid's own polish (polish_catch from
  // SQP's answer), and the costs are compared at the same stopping rule.
  const int n = testing::scaled(600);
  auto sqp = make_planner("sqp", robot());
  auto hybrid = make_planner("ds+sqp", robot());
  const SqpParams params = SqpParams::defaults(robot());
  const double cone = 0.99 * params.normal_tol;
  int both = 0, hybrid_cheaper = 0, sqp_cheaper = 0, sqp_outside = 0;
  double raw_sqp = 0.0, feasible_sqp = 0.0, by_hybrid = 0.0, worst = 0.0;
  double outside_sqp = -kPi, outside_polished = -kPi, outside_hybrid = -kPi;
  for (int i = 0; i < n; ++i) {
    const CatchProblem p = testing::start_problem(testing::table1_throw(1, static_cast<std::uint64_t>(i)));
    const PlanResult s = sqp->plan(p), h = hybrid->plan(p);
    if (s.status != PlanStatus::Success || h.status != PlanStatus::Success) continue;
    const PlanResult f = polish_catch(robot(), params, p, s.q_f, s.t_f, 40);
    ASSERT_EQ(f.status, PlanStatus::Success) << "throw " << i;
    const CatchVerification vs = verify_catch(robot(), p, s.q_f, s.t_f), vf = verify_catch(robot(), p, f.q_f, f.t_f),
                            vh = verify_catch(robot(), p, h.q_f, h.t_f);
    sqp_outside += vs.normal_error > cone;
    outside_sqp = std::max(outside_sqp, vs.normal_error - cone);
    outside_polished = std::max(outside_polished, vf.normal_error - cone);
    outside_hybrid = std::max(outside_hybrid, vh.normal_error - cone);
    // The same optimum: equal to well within the solvers' tolerances.
    EXPECT_NEAR(h.cost, f.cost, 1e-8 * (1.0 + f.cost)) << "throw " << i;
    ++both;
    raw_sqp += s.cost;
    feasible_sqp += f.cost;
    by_hybrid += h.cost;
    hybrid_cheaper += h.cost < f.cost;
    sqp_cheaper += f.cost < h.cost;
    worst = std::max(worst, (h.cost - f.cost) / f.cost);
  }
  std::printf("table1, %d throws both catch: mean cost SQP %.12f (%d outside its cone), SQP on its constraints "
              "%.12f, DS+SQP %.12f; DS+SQP cheaper on %d, dearer on %d, by at most %.2e\n",
              both, raw_sqp / both, sqp_outside, feasible_sqp / both, by_hybrid / both, hybrid_cheaper, sqp_cheaper,
              worst);
  std::printf("farthest outside the cone: SQP %.2e rad, SQP on its constraints %.2e, DS+SQP %.2e\n", outside_sqp,
              outside_polished, outside_hybrid);
  EXPECT_GT(both, n * 99 / 100);
  EXPECT_LE(outside_hybrid, outside_sqp);
  EXPECT_LE(by_hybrid, feasible_sqp * (1.0 + 1e-11));
}

}  // namespace
}  // namespace catchsim
