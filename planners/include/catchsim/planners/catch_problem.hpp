#pragma once
/// The catch problem of Eqn 3, shared by every planner: ball prediction, cost (Eqn 9),
/// feasibility (Eqn 6 end-point limits, Eqn 7 catch space) and an independent verification.

#include "catchsim/planners/ball.hpp"
#include "catchsim/robot/kinematics.hpp"
#include "catchsim/robot/robot_model.hpp"
#include "catchsim/robot/trapezoid.hpp"

#include <limits>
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
  /// The largest speed of the ball relative to the cup at which it stays in (retention_speed, m/s):
  /// a matched catch with impact_bound refuses faster ones. Infinite: no bound known.
  double impact_speed_max = std::numeric_limits<double>::infinity();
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
/// The same, given ee = forward_kinematics(model, q_f) (a matched catch computes it with the Jacobian).
Feasibility check_feasibility(const RobotModel& model, const CatchProblem& problem, const JointVector& q_f,
                              double t_f, const EndEffector& ee);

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
                               double normal_tol = 0.017453292519943295, const JointVector* qd_f = nullptr);

/// Beyond the paper: a catch whose cup moves with the ball. Each planner reads these keys from its
/// spec (`ds:match=0.6,soft=1`); with match=0 (the default) it is the paper's planner exactly.
struct CatchMatching {
  double share = 0.0;     ///< match: the cup's velocity at the catch as a share of the ball's, along it
  int steps = 4;          ///< match_steps: shares tried, share * k / steps for k = steps down to 0
  double weight = 1.0;    ///< impact_weight: Eqn 9's cost gains weight * (relative impact speed)^2
  /// impact_bound: refuse a catch faster than the problem's impact_speed_max. Off by default: under
  /// `lab` the bottle's bound (1.68 m/s) is below what Table II lets the cup match, so it refuses nearly every catch (DS planned none of 75 fig5 throws).
  bool bound = false;
  double softness = 0.0;  ///< soft: soft hands after the catch (plan_soft_stop); 0 the paper's stops

  bool on() const { return share > 0.0; }
  /// The keys, flat in the planner's own list.
  void fields(fields::Archive& a);
};

/// A matched catch's final motion: the joint velocities at t_f and what they leave of the impact.
struct MatchedCatch {
  bool ok = false;
  double share = 0.0;
  double impact_speed = 0.0;  ///< |b_v(t_f) - the cup's velocity|, m/s
  double cost = 0.0;          ///< weight * impact_speed^2, added to Eqn 9's
  bool beaten = false;        ///< not ok because every share left costs more than cost_above
  JointVector qd_f = JointVector::Zero();
};

/// The joint velocities, least in each joint's share of its qd_max, that move the catch point at
/// v_W while the approach axis keeps its direction (the cup translates).
JointVector cup_velocity_to_joints(const RobotModel& model, const JointVector& q, const Eigen::Vector3d& v_W);

/// The largest share of matching's grid whose matched ramps are feasible for every joint, whose
/// stops after the catch (soft or not, as matching says) end within the position limits, and whose
/// relative speed is within the bound: the cheapest, since the cost falls with the share.
/// q_f must already pass check_feasibility.
MatchedCatch match_catch(const RobotModel& model, const CatchProblem& problem, const JointVector& q_f, double t_f,
                         const CatchMatching& matching);
/// The same, given ee and J, the end effector and Jacobian at q_f; shares whose cost exceeds
/// cost_above are not tried (a search's branch that cannot win there): the result is then not ok,
/// and beaten.
MatchedCatch match_catch(const RobotModel& model, const CatchProblem& problem, const JointVector& q_f, double t_f,
                         const CatchMatching& matching, const EndEffector& ee, const EndEffectorJacobian& J,
                         double cost_above);

/// The largest relative speed at which a ball that rebounds from the bottom of a cup with
/// restitution e does not climb the depth h back out under gravity: sqrt(2 g h) / e.
double retention_speed(double depth, double restitution);

}  // namespace catchsim
