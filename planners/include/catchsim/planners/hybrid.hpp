#pragma once
/// DS+SQP: the discrete search finds the basin; our own small SQP (polish_catch) polishes its best
/// sample over all nine variables (q6 and t_f free), and runs once more from where SQP starts;
/// when the grid holds no catch, NLopt's SLSQP runs from the current configuration exactly as the
/// SQP planner does. The cheapest verified answer wins, so the hybrid catches whatever the grid or
/// SQP catches.

#include "catchsim/planners/discrete_search.hpp"
#include "catchsim/planners/sqp.hpp"

namespace catchsim {

struct HybridParams {
  /// The grid (positional in a spec). Coarser than DS's default: the polish makes up the cost, and
  /// on both benchmark sets it loses no catch against (0.05, 0.05, 0.05).
  double dx = 0.10, dy = 0.10, dt = 0.05;
  bool auto_range = true;                  ///< the grid's base window by reach (DiscreteSearchParams)
  double range_x = 0.35, range_y = 0.35;   ///< the window when auto_range is false, m
  double t_cap = 1.0;                      ///< cap on T_max (Eqn 10), s
  double q6 = 1.5707963267948966;          ///< the grid's fixed sixth joint, rad (q6_deg in a spec)
  int polish_iterations = 40;  ///< polish_catch budget, QP steps, from each start
  int max_evals = 200;                     ///< SLSQP budget from the current configuration
  double t_init = 0.5;                     ///< that run's initial catch time, s
  /// Matched catches and soft hands: the grid searches the share (as DS does); each polished
  /// catch takes its best share (apply_matching) and competes on the cost with it.
  CatchMatching matching;

  void fields(fields::Archive& a);
  void validate() const;
  static HybridParams defaults(const RobotModel& model);
  DiscreteSearchParams grid() const;
  SqpParams sqp() const;
};

class HybridPlanner final : public Planner {
 public:
  HybridPlanner(const RobotModel& model, const HybridParams& params);
  std::string name() const override;
  const HybridParams& params() const { return params_; }

 protected:
  PlanResult solve(const CatchProblem& problem) override;

 private:
  RobotModel model_;
  HybridParams params_;
  SqpParams sqp_;
  DiscreteSearchPlanner grid_;
};

}  // namespace catchsim
