#include "catchsim/planners/hybrid.hpp"

namespace catchsim {

void HybridParams::fields(fields::Archive& a) {
  a.number("dx", dx, fields::positive());
  a.number("dy", dy, fields::positive());
  a.number("dt", dt, fields::positive());
  a.boolean("auto_range", auto_range);
  a.number("range_x", range_x, fields::non_negative());
  a.number("range_y", range_y, fields::non_negative());
  a.number("t_cap", t_cap, fields::positive());
  a.number("q6_deg", q6, fields::finite(), fields::Need::Required, kPi / 180.0);
  a.integer("polish_iterations", polish_iterations, 1, 1000000000);
  a.integer("max_evals", max_evals, 1, 1000000000);
  a.number("t_init", t_init, fields::positive());
  matching.fields(a);
}

void HybridParams::validate() const {
  fields::validate(fields::of(*this), "ds+sqp");
  grid().validate();
  sqp().validate();
}

HybridParams HybridParams::defaults(const RobotModel& model) {
  HybridParams p;
  p.q6 = model.q6_fixed;
  return p;
}

DiscreteSearchParams HybridParams::grid() const {
  DiscreteSearchParams g;
  g.dx = dx;
  g.dy = dy;
  g.dt = dt;
  g.range_x = range_x;
  g.range_y = range_y;
  g.auto_range = auto_range;
  g.t_cap = t_cap;
  g.q6 = q6;
  g.matching = matching;
  return g;
}

SqpParams HybridParams::sqp() const {
  SqpParams s;
  s.t_cap = t_cap;
  s.t_init = t_init;
  s.max_evals = max_evals;
  return s;
}

HybridPlanner::HybridPlanner(const RobotModel& model, const HybridParams& params)
    : model_(model), params_(params), sqp_(params.sqp()), grid_(model, params.grid()) {
  params_.validate();
}

std::string HybridPlanner::name() const {
  return planner_name("DS+SQP", {"dx", "dy", "dt"}, fields::of(params_), fields::of(HybridParams::defaults(model_)));
}

PlanResult HybridPlanner::solve(const CatchProblem& problem) {
  const PlanResult grid = grid_.plan(problem);
  PlanResult best = grid;
  int evaluations = 0;
  const auto keep_cheaper = [&](PlanResult r) {
    evaluations += r.stats.evaluations;
    apply_matching(model_, problem, params_.matching, r);
    if (r.status == PlanStatus::Success && (best.status != PlanStatus::Success || r.cost < best.cost)) best = r;
  };
  if (grid.status == PlanStatus::Success) {
    keep_cheaper(polish_catch(model_, sqp_, problem, grid.q_f, grid.t_f, params_.polish_iterations));
    // And from where SQP starts, for a basin cheaper than the grid's best sample's.
    keep_cheaper(polish_catch(model_, sqp_, problem, problem.q0, params_.t_init, params_.polish_iterations));
  } else {
    // No catch on the grid: SLSQP's robustness from afar, exactly as the SQP planner runs it.
    keep_cheaper(slsqp_catch(model_, sqp_, problem, problem.q0, params_.t_init, params_.max_evals));
  }
  best.stats.evaluations = evaluations;
  const PlanStats& g = grid.stats;
  best.stats.grid_samples = g.grid_samples;
  best.stats.evaluated_samples = g.evaluated_samples;
  best.stats.ik_solutions = g.ik_solutions;
  best.stats.feasible_samples = g.feasible_samples;
  return best;
}

}  // namespace catchsim
