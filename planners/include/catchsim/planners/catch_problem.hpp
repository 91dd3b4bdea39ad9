#pragma once
/// The catch problem of Eqn 3, shared by every planner: ball prediction, cost (Eqn 9),
/// feasibility (Eqn 6 end-point limits, Eqn 7 catch space) and an independent verification.

#include "catchsim/planners/ball.hpp"
#include "catchsim/robot/robot_model.hpp"
#include "catchsim/robot/trapezoid.hpp"

#include <string>

namespace catchsim {

/// Eqn 9 weights: w1 on the arm, w2 on the base.
struct CostWeights {
  double arm = 1.0;
  double base = 5.0;
};

struct CatchProblem {
  BallParabola ball;                       ///< prediction, t = 0 is now
  JointVector q0 = JointVector::Zero();    ///< current joint positions
  JointVector qd0 = JointVector::Zero();   ///< current joint velocities
  CostWeights weights;
  double floor_z = 0.0;                    ///< height at which the ball is lost (Eqn 10)
};

/// Throws InputError naming the first non-finite or meaningless value.
void validate_problem(const CatchProblem& problem);

/// Eqn 9: w1 |q_a0 - q_af|^2 + w2 |q_b0 - q_bf|^2.
double catch_cost(const CatchProblem& problem, const JointVector& q_f);

/// Latest catch time: the ball reaches the floor (Eqn 10), capped by t_cap.
double catch_horizon(const CatchProblem& problem, double t_cap);

enum class Violation {
  None,
  Time,           ///< t_f not positive or not finite
  PositionLimit,  ///< q_f outside [q_min, q_max]
  Ramp,           ///< Eqn 5/6: q_f not reachable by a trapezoid within qd_max at t_f
  CatchSpace,     ///< Eqn 7: catch point outside the semi-cylinder
};

const char* to_string(Violation v);

struct Feasibility {
  Violation violation = Violation::None;
  int joint = -1;
  bool ok() const { return violation == Violation::None; }
};

/// True when joint i can end at q at t_f: within its position limits and its ramp's reach.
inline bool joint_end_feasible(const ReachInterval& reach, const JointLimits& limits, double q) {
  return q >= limits.q_min && q <= limits.q_max && reach.contains(q);
}

/// The inequality constraints of Eqn 3 (simplified to Eqns 6 and 7) for a catch configuration.
Feasibility check_feasibility(const RobotModel& model, const CatchProblem& problem,
                              const JointVector& q_f, double t_f);

/// An independent check of a planner's answer: FK against the predicted ball, the trapezoids
/// solved with plan_ramp (not the planner's reach tables), every limit.
struct CatchVerification {
  bool ok = false;
  double position_error = 0.0;  ///< |FK_p(q_f) - b_p(t_f)|, m
  double normal_error = 0.0;    ///< angle between FK_n(q_f) and -b_v(t_f), rad
  std::string failure;          ///< empty when ok
};

CatchVerification verify_catch(const RobotModel& model, const CatchProblem& problem,
                               const JointVector& q_f, double t_f, double position_tol = 1e-3,
                               double normal_tol = 0.017453292519943295);

}  // namespace catchsim
