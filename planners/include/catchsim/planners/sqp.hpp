#pragma once
/// The SQP baseline: NLopt's SLSQP over (q_f, t_f), 9 variables, with the same constraints and cost
/// as the discrete search. Equalities: FK position = b_p(t_f), FK normal = -b_v(t_f) direction.

#include "catchsim/planners/planner.hpp"

namespace catchsim {

struct SqpParams {
  double t_init = 0.5;       ///< initial catch time, s (the paper's choice)
  double t_cap = 1.0;        ///< cap on T_max (Eqn 10), s
  int max_evals = 200;       ///< deterministic budget: objective evaluations
  double max_time_ms = 0.0;  ///< optional wall-clock budget; 0 = none (a budget makes results timing-dependent)
  double position_tol = 1e-3;  ///< accepted |FK_p - b_p|, m
  double normal_tol = 0.017453292519943295;  ///< accepted normal error, rad (normal_tol_deg in a spec)

  /// The spec's parameters: t_init, t_cap, max_evals, max_time_ms, position_tol, normal_tol_deg.
  void fields(fields::Archive& a);
  void validate() const;
  static SqpParams defaults(const RobotModel&) { return {}; }
};

class SqpPlanner final : public Planner {
 public:
  SqpPlanner(const RobotModel& model, const SqpParams& params);
  std::string name() const override;
  const SqpParams& params() const { return params_; }

 protected:
  PlanResult solve(const CatchProblem& problem) override;

 private:
  RobotModel model_;
  SqpParams params_;
};

}  // namespace catchsim
