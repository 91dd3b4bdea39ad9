#pragma once
/// One interface for every catch planner, chosen by a spec string such as "ds", "ds(0.1,0.1,0.05)",
/// "ds:dx=0.05,dt=0.01" or "sqp:max_evals=200".

#include "catchsim/planners/catch_problem.hpp"
#include "catchsim/core/fields.hpp"

#include <memory>
#include <string>
#include <vector>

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
  double cost = 0.0;  ///< Eqn 9's, plus a matched catch's impact cost
  PlanStats stats;
  /// A matched catch (CatchMatching on): the ramps arrive at match.qd_f. Otherwise Eqn 5's ramps.
  bool matched = false;
  MatchedCatch match;
  double softness = 0.0;  ///< the stops after the catch: CatchMatching::softness
};

/// A successful plan's final motion by `matching`: with it off, the paper's ramps (and the
/// softness); on, the best share for its (q_f, t_f) by match_catch, or NoSolution when none is
/// feasible. For planners that choose (q_f, t_f) without the cup's velocity.
void apply_matching(const RobotModel& model, const CatchProblem& problem, const CatchMatching& matching,
                    PlanResult& result);

class Planner {
 public:
  virtual ~Planner() = default;
  /// Canonical name with parameters, e.g. "DS(0.05,0.05,0.05)", "DS(0.05,0.05,0.05 range_x=0.7)"
  /// or "SQP"; the parameters left at their defaults are left out.
  virtual std::string name() const = 0;
  /// Validates the problem (InputError when it is not finite or not within the robot's limits),
  /// then plans from its current state with solve() and measures the time that took. Not const:
  /// planners keep scratch space so that a plan allocates nothing.
  PlanResult plan(const CatchProblem& problem);

 protected:
  /// Plans from a validated problem: the outcome is in the status, nothing is thrown.
  virtual PlanResult solve(const CatchProblem& problem) = 0;
};

/// What makes a successful result no catch at all (a non-finite or negative q_f, t_f or cost),
/// or "" when it is one or is not a success.
std::string plan_result_problem(const PlanResult& result);

/// Builds a planner from its spec; throws InputError naming the unknown name or bad parameter.
std::unique_ptr<Planner> make_planner(const std::string& spec, const RobotModel& model);

/// Help text listing the planner specs and their parameters with defaults.
std::string planner_spec_help();

/// `label(p1,p2,p3 key=value ...)`: the positional parameters, then every other one that differs
/// from its default; `label` alone when there is nothing to show. For Planner::name().
std::string planner_name(const std::string& label, const std::vector<std::string>& positional,
                         const fields::FieldList& params, const fields::FieldList& defaults);

}  // namespace catchsim
