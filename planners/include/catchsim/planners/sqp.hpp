#pragma once
/// The SQP baseline: NLopt's SLSQP over (q_f, t_f), 9 variables, with the same constraints and cost
/// as the discrete search and analytic gradients. Equalities: FK position = b_p(t_f). The approach
/// axis is, by default, one inequality: within 0.99 normal_tol of -b_v(t_f), the cone verify_catch
/// accepts less a margin for SLSQP's tolerance. Stated as two equalities (the normal orthogonal to
/// two vectors normal to b_v, `approach=equalities`) it catches 3.7 points fewer of the hard
/// planning set, because it must end on the cone's axis (issue 16).

#include "catchsim/planners/planner.hpp"

namespace catchsim {

enum class Approach {
  Cone,        ///< n . (-b_v_hat) >= cos(0.99 normal_tol)
  Equalities,  ///< n orthogonal to two directions normal to b_v, and n . b_v_hat <= -0.5
};

struct SqpParams {
  double t_init = 0.5;       ///< initial catch time, s (the paper's choice)
  double t_cap = 1.0;        ///< cap on T_max (Eqn 10), s
  int max_evals = 200;       ///< deterministic budget: objective evaluations
  double max_time_ms = 0.0;  ///< optional wall-clock budget; 0 = none (a budget makes results timing-dependent)
  double position_tol = 1e-3;  ///< accepted |FK_p - b_p|, m
  double normal_tol = 0.017453292519943295;  ///< accepted normal error, rad (normal_tol_deg in a spec)
  Approach approach = Approach::Cone;
  double xtol_rel = 1e-10, ftol_rel = 1e-12;  ///< SLSQP's stopping tolerances
  double time_scale = 1.0;  ///< SLSQP's variable for t_f is time_scale * t_f (arm joints: 1)
  /// Matched catches and soft hands: the share is chosen for SLSQP's (q_f, t_f) (apply_matching),
  /// which its own cost does not see.
  CatchMatching matching;

  /// The spec's parameters: t_init, t_cap, max_evals, max_time_ms, position_tol, normal_tol_deg,
  /// approach (cone or equalities).
  void fields(fields::Archive& a);
  void validate() const;
  static SqpParams defaults(const RobotModel&) { return {}; }
};

/// One SLSQP run from (q_init, t_init) within `max_evals` objective evaluations: projected onto
/// the limits and ramp reach, then accepted only if verify_catch (at the params' tolerances) and
/// check_feasibility accept it. The core of SqpPlanner and of the hybrid's polish.
PlanResult slsqp_catch(const RobotModel& model, const SqpParams& params, const CatchProblem& problem,
                       const JointVector& q_init, double t_init, int max_evals);

/// A small SQP of our own from a catch the grid found: the cost's exact Hessian to start, damped
/// BFGS on the Lagrangian, a working set of active inequalities, an l1 merit line search; at most
/// `max_iterations` QP steps, then checked like slsqp_catch. The same constraints as SLSQP's, at a
/// tenth of its overhead per step (NLopt's SLSQP spends ~80 % of its time in its own subproblem).
PlanResult polish_catch(const RobotModel& model, const SqpParams& params, const CatchProblem& problem,
                        const JointVector& q_init, double t_init, int max_iterations);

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
