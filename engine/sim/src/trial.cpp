#include "catchsim/sim/trial.hpp"

#include "catchsim/planners/planner.hpp"
#include "catchsim/robot/kinematics.hpp"
#include "catchsim/robot/links_spec.hpp"
#include "catchsim/robot/trapezoid.hpp"

#include <chrono>
#include <cmath>
#include <optional>

namespace catchsim {
namespace {

using Clock = std::chrono::steady_clock;

/// Adds the time since `mark` to `bucket` and moves the mark.
void lap(Clock::time_point& mark, double& bucket) {
  const Clock::time_point now = Clock::now();
  bucket += std::chrono::duration<double>(now - mark).count();
  mark = now;
}

/// A plan waiting for its modelled computation time to pass, or already driving the robot.
struct ActivePlan {
  CatchTrajectory trajectory;
  double t_start = 0.0;   ///< time the trajectory was generated from (the plan's t = 0)
  double t_active = 0.0;  ///< time from which it drives the robot
  double t_catch = 0.0;   ///< absolute planned catch time
  double cost = 0.0;
};

}  // namespace

void CupGeometry::fields(fields::Archive& a) {
  a.number("inner_radius", inner_radius, fields::positive());
  a.number("bottom", bottom);
  a.number("rim", rim);
}

void CupGeometry::validate() const {
  fields::validate(fields::of(*this), "cup");
  if (!(rim > bottom))
    throw InputError("cup: rim: must be above the bottom (" + format_value(bottom) + "), got " + format_value(rim));
}

CupGeometry load_cup_geometry(const std::string& links_json, const RobotModel& model) {
  const LinksSpec spec = load_links_spec(links_json, model);
  CupGeometry g;
  g.inner_radius = spec.cup_inner_radius;
  g.bottom = spec.cup_bottom;
  g.rim = spec.cup_bottom + spec.cup_inner_depth;
  return g;
}

BallParams load_ball_params(const std::string& path) {
  BallParams b;
  fields::from_json(fields::read_file(path, "ball description", 1u << 20), path, b);
  return b;
}

void TrialConfig::shared_fields(fields::Archive& a) {
  a.object("mocap", mocap);
  a.object("estimator", estimator);
  a.object("gains", gains);
  a.object("world", world);
  a.object("cup", cup);
  a.number("plan_latency", plan_latency, fields::non_negative());
  a.number("max_time", max_time, fields::positive());
  a.number("hold_time", hold_time, fields::non_negative());
}

void TrialConfig::fields(fields::Archive& a) {
  a.text("planner", planner);
  shared_fields(a);
  a.unsigned64("seed", seed);
  a.unsigned64("index", index);
  a.boolean("oracle", oracle);
}

void TrialConfig::validate() const {
  fields::validate(fields::of(*this), "trial");
  estimator.validate();
  cup.validate();
}

std::string trial_config_json(const TrialConfig& config) { return fields::to_json(config); }

TrialConfig trial_config_from_json(const std::string& text, const std::string& where) {
  TrialConfig c;
  fields::from_json(text, where, c);
  try {
    c.validate();
  } catch (const InputError& e) {
    throw InputError(where + ": " + e.what());
  }
  return c;
}

const char* to_string(Outcome outcome) {
  switch (outcome) {
    case Outcome::Caught: return "caught";
    case Outcome::NoPlan: return "no_plan";
    case Outcome::Late: return "late";
    case Outcome::HitRim: return "hit_rim";
    case Outcome::BouncedOut: return "bounced_out";
    case Outcome::Missed: return "missed";
    case Outcome::NumericalFailure: return "numerical_failure";
  }
  return "unknown";
}

TrialResult run_trial(const RobotModel& model, const RobotDescription& description,
                      const TrialConfig& config, const Throw& ball_throw, TrialObserver* observer) {
  config.validate();
  if (!ball_throw.p.allFinite() || !ball_throw.v.allFinite())
    throw InputError("trial: the throw's release state must be finite");
  World world(description, model, config.world);
  MocapSensor mocap(config.mocap, config.seed, config.index);
  BallEstimator estimator(config.estimator);
  const std::unique_ptr<Planner> planner = make_planner(config.planner, model);
  const int cup_link = description.link_index("cup");
  if (cup_link < 0) throw InputError(description.source + ": no link named 'cup'");

  world.set_robot_state(model.q_start, JointVector::Zero());
  world.set_ball_state(ball_throw.p, ball_throw.v);

  TrialResult result;
  std::vector<MocapObservation> in_flight;  // measured, not yet available (latency)
  std::optional<ActivePlan> active, pending;
  const double dt = config.world.dt;
  const long max_steps = static_cast<long>(std::ceil(config.max_time / dt));
  bool was_inside = false, hit_cup_outside = false, numerical_failure = false;
  double inside_since = -1.0, closest_ref = INFINITY;
  result.closest_distance = INFINITY;
  JointVector q_hold = model.q_start;

  TrialTiming& timing = result.timing;
  const Clock::time_point start = Clock::now();
  Clock::time_point mark = start;
  for (long step = 0; step <= max_steps; ++step) {
    const double t = world.time();
    const JointVector q = world.joint_positions(), qd = world.joint_velocities();
    const Eigen::Vector3d ball = world.ball_position();

    // Sensing: sample, hold through the latency, hand to the estimator in order.
    bool new_estimate = false;
    std::optional<BallParabola> fit;  // the estimator's fit at t, when an observer already needed it
    if (config.oracle) {
      new_estimate = mocap.sample_due(t);
      if (new_estimate) mocap.observe(ball, t);  // keeps the sample clock moving
    } else if (mocap.sample_due(t)) {
      if (auto obs = mocap.observe(ball, t)) {
        in_flight.push_back(*obs);
        if (observer != nullptr) observer->observation(*obs);
      }
    }
    while (!in_flight.empty() && in_flight.front().t_available <= t + 1e-12) {
      const MocapObservation obs = in_flight.front();
      in_flight.erase(in_flight.begin());
      fit.reset();
      const bool accepted = estimator.observe(obs.t_measured, obs.p_W) == ObserveStatus::Accepted;
      if (accepted && observer != nullptr && estimator.has_state()) {
        if (estimator.has_fit()) fit = estimator.fit(t);
        observer->estimate(t, estimator, fit ? &*fit : nullptr);
      }
      new_estimate = accepted || new_estimate;
    }

    lap(mark, timing.estimation);

    // Re-planning on every new estimate, until the active plan's catch time has passed. The planner
    // computes one plan at a time: while a plan is still being computed (pending), new estimates
    // only update the estimator.
    const bool catching = !active || t < active->t_catch;
    if (new_estimate && (config.oracle || estimator.has_fit()) && catching && !pending) {
      CatchProblem problem;
      problem.ball = config.oracle ? BallParabola::ballistic(ball, world.ball_velocity())
                     : fit        ? *fit
                                  : estimator.fit(t);
      problem.q0 = q;
      problem.qd0 = qd;
      PlanResult plan;
      try {
        plan = planner->plan(problem);
      } catch (const InputError&) {
        numerical_failure = true;
        break;
      }
      result.plan_ms.push_back(plan.stats.compute_ms);
      bool accepted = false;
      if (plan.status == PlanStatus::Success) {
        const CatchTrajectoryResult traj = plan_catch_trajectory(model, q, qd, plan.q_f, plan.t_f);
        if (traj.status == RampStatus::Ok) {
          ++result.plans;
          accepted = true;
          pending = ActivePlan{traj.trajectory, t, t + config.plan_latency, t + plan.t_f, plan.cost};
        } else {
          ++result.plan_failures;
        }
      } else {
        ++result.plan_failures;
      }
      if (observer != nullptr) observer->plan(t, plan, accepted, t + config.plan_latency);
    }
    if (pending && t >= pending->t_active - 1e-12) {
      active = pending;
      pending.reset();
      result.catch_time = active->t_catch;
      result.cost = active->cost;
    }

    lap(mark, timing.planning);

    // Control: follow the active plan's references, or hold the start pose.
    JointVector q_ref = q_hold, qd_ref = JointVector::Zero(), qdd_ref;
    if (active) active->trajectory.sample(t - active->t_start, q_ref, qd_ref, qdd_ref);
    result.max_tracking_error =
        std::max(result.max_tracking_error, (q - q_ref).head<kArmDof>().cwiseAbs().maxCoeff());
    const JointVector cmd = pd_velocity_command(model, config.gains, q_ref, qd_ref, q, qd);
    world.command_velocities(cmd);
    if (observer != nullptr) observer->step(step, {t, ball, world.ball_velocity(), q, qd, q_ref, qd_ref, cmd}, world);

    // Outcome bookkeeping on the state before the step.
    const Eigen::Vector3d p_catch = forward_kinematics(model, q).p_WE;
    const double d = (ball - p_catch).norm();
    if (d < result.closest_distance) {
      result.closest_distance = d;
      result.closest_time = t;
    }
    closest_ref = std::min(closest_ref, (ball - forward_kinematics(model, q_ref).p_WE).norm());
    const Eigen::Vector3d p_C = world.link_frame(cup_link).inverse() * ball;
    const bool inside = std::hypot(p_C.x(), p_C.y()) < config.cup.inner_radius && p_C.z() > config.cup.bottom &&
                        p_C.z() < config.cup.rim;
    if (inside) {
      if (inside_since < 0.0) inside_since = t;
      was_inside = true;
      if (t - inside_since >= config.hold_time) {
        result.outcome = Outcome::Caught;
        result.end_time = t;
        break;
      }
    } else {
      inside_since = -1.0;
    }

    lap(mark, timing.control);
    world.step();
    ++timing.steps;
    lap(mark, timing.physics);
    if (!world.state_finite()) {
      numerical_failure = true;
      break;
    }
    const BallContacts contacts = world.ball_contacts();
    if (contacts.robot && contacts.robot_link == cup_link && !inside) hit_cup_outside = true;
    result.end_time = world.time();
    lap(mark, timing.control);
    if (contacts.floor) break;
  }

  timing.total = std::chrono::duration<double>(Clock::now() - start).count();
  if (result.outcome != Outcome::Caught) {
    if (numerical_failure) result.outcome = Outcome::NumericalFailure;
    else if (result.plans == 0) result.outcome = Outcome::NoPlan;
    else if (was_inside) result.outcome = Outcome::BouncedOut;
    else if (hit_cup_outside) result.outcome = Outcome::HitRim;
    // The reference would have met the ball but the robot had not got there.
    else if (closest_ref < config.cup.inner_radius && result.closest_distance >= config.cup.inner_radius)
      result.outcome = Outcome::Late;
    else result.outcome = Outcome::Missed;
  }
  if (!result.plan_ms.empty()) {
    double sum = 0.0;
    for (double ms : result.plan_ms) {
      sum += ms;
      result.max_plan_ms = std::max(result.max_plan_ms, ms);
    }
    result.mean_plan_ms = sum / static_cast<double>(result.plan_ms.size());
  }
  if (observer != nullptr) observer->finish(result);
  return result;
}

}  // namespace catchsim
