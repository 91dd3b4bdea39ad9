#pragma once
/// One interface for every catch planner, chosen by a spec string such as "ds", "ds(0.1,0.1,0.05)",
/// "ds:dx=0.05,dt=0.01" or "sqp:max_evals=200".

#include "catchsim/planners/catch_problem.hpp"

#include <memory>
#include <string>

namespace catchsim {

enum class PlanStatus {
  Success,
  NoSolution,    ///< no feasible catch configuration exists on the planner's terms
  NotConverged,  ///< the optimiser stopped without a verified feasible answer
};

const char* to_string(PlanStatus status);

struct PlanStats {
  int grid_samples = 0;        ///< DS: (x, y, t_f) samples in the grid for this horizon
  int evaluated_samples = 0;   ///< DS: samples that reached the IK (the rest were bounded away)
  int ik_solutions = 0;        ///< DS: complete, feasible IK branches the cost bound did not cut
  int feasible_samples = 0;    ///< DS: samples with at least one such branch
  int evaluations = 0;         ///< SQP: objective evaluations
  double compute_ms = 0.0;     ///< wall-clock time of plan(); measured, never used in decisions
};

struct PlanResult {
  PlanStatus status = PlanStatus::NoSolution;
  JointVector q_f = JointVector::Zero();
  double t_f = 0.0;
  double cost = 0.0;
  PlanStats stats;
};

class Planner {
 public:
  virtual ~Planner() = default;
  /// Canonical name with parameters, e.g. "DS(0.05,0.05,0.05)" or "SQP".
  virtual std::string name() const = 0;
  /// Plans from the problem's current state. Throws InputError for invalid problems.
  /// Not const: planners keep scratch space so that a plan allocates nothing.
  virtual PlanResult plan(const CatchProblem& problem) = 0;
};

/// Builds a planner from its spec; throws InputError naming the unknown name or bad parameter.
std::unique_ptr<Planner> make_planner(const std::string& spec, const RobotModel& model);

/// Help text listing the planner specs and their parameters with defaults.
std::string planner_spec_help();

}  // namespace catchsim
