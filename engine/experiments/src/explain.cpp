#include "catchsim/experiments/explain.hpp"

#include "catchsim/robot/kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>

namespace catchsim {

const char* to_string(FailureCause cause) {
  for (const auto& [name, c] : kCauseNames)
    if (c == cause) return name;
  return "unknown";
}

void PlanEvent::fields(fields::Archive& a) {
  a.number("t", t);
  a.number("estimate_age", estimate_age);
  a.boolean("accepted", accepted);
  a.number("t_catch", t_catch);
  a.number("lead", lead);
  a.vector3("planned", planned);
  a.vector3("actual", actual);
  a.number("error", error);
}

void Explanation::fields(fields::Archive& a) {
  a.enumeration("outcome", outcome, kOutcomeNames);
  a.enumeration("cause", cause, kCauseNames);
  a.text("reason", reason);
  a.number("mouth_tolerance", mouth_tolerance);
  a.number("tracking_error", tracking_error);
  a.number("contact_t", contact_t);
  a.number("contact_offset", contact_offset);
  a.number("contact_speed", contact_speed);
  a.number("retention_speed", retention_speed);
  a.integer("bounces", bounces, 0, 1LL << 31);
  a.objects("plans", plans);
}

const PlanEvent* Explanation::last_accepted() const {
  const auto last = std::find_if(plans.rbegin(), plans.rend(), [](const PlanEvent& p) { return p.accepted; });
  return last == plans.rend() ? nullptr : &*last;
}

ExplainObserver::ExplainObserver(const RobotModel& model, const RobotDescription& description,
                                 const TrialConfig& config)
    : model_(model), config_(config), cup_link_(description.link_index(config.world.cup_link)) {}

void ExplainObserver::estimate(double, const BallEstimator& estimator, const BallParabola*) {
  if (estimator.has_state()) newest_sample_ = estimator.state().t;
}

void ExplainObserver::plan(double t, const PlanResult& plan, bool accepted, double t_active) {
  PlanEvent e;
  e.t = t;
  e.estimate_age = config_.oracle || newest_sample_ < 0.0 ? -1.0 : t - newest_sample_;
  e.accepted = accepted;
  if (plan.status == PlanStatus::Success) {
    e.t_catch = t_active + plan.t_f;
    e.lead = plan.t_f;
    e.planned = forward_kinematics(model_, plan.q_f).p_WE;
  }
  plans_.push_back(e);
}

void ExplainObserver::step(long, const StepRecord& s, const World&) { steps_.push_back(s); }

void ExplainObserver::contact(const BallImpact& impact) {
  ++bounces_;
  if (impact.link >= 0 && first_robot_contact_ < 0.0) first_robot_contact_ = impact.t;
  if (impact.link == cup_link_ && !touched_cup_) {
    touched_cup_ = true;
    first_cup_ = impact;
  }
}

void ExplainObserver::finish(const TrialResult& result) { result_ = result; }

namespace {

/// The step nearest t.
const StepRecord* nearest(const std::vector<StepRecord>& steps, double t) {
  const StepRecord* best = nullptr;
  for (const StepRecord& s : steps)
    if (best == nullptr || std::abs(s.t - t) < std::abs(best->t - t)) best = &s;
  return best;
}

std::string cm(double m) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f cm", 100.0 * m);
  return b;
}

}  // namespace

Explanation ExplainObserver::explanation() const {
  Explanation e;
  e.outcome = result_.outcome;
  const CupShape& cup = config_.cup.shape;
  e.mouth_tolerance = cup.inner_radius_at(cup.rim - 1e-6) - config_.world.ball.radius;
  e.retention_speed = config_.cup.retention_speed(config_.world.ball.radius);
  e.bounces = bounces_;
  // The ball's free flight: the recorded states until it first met the robot, then ballistic from
  // the last of them, so that a plan is measured against where the ball would have been.
  const StepRecord* last_free = nullptr;
  for (const StepRecord& s : steps_)
    if (first_robot_contact_ < 0.0 || s.t < first_robot_contact_ - 1e-9) last_free = &s;
  for (PlanEvent p : plans_) {
    if (p.t_catch >= 0.0 && last_free != nullptr) {
      if (p.t_catch <= last_free->t) {
        p.actual = nearest(steps_, p.t_catch)->ball_p;
      } else {
        const double dt = p.t_catch - last_free->t;
        p.actual = last_free->ball_p + last_free->ball_v * dt + 0.5 * dt * dt * Eigen::Vector3d(0, 0, -kGravity);
      }
      p.error = (p.planned - p.actual).norm();
    }
    e.plans.push_back(p);
  }
  if (const PlanEvent* last = e.last_accepted()) {
    if (const StepRecord* s = nearest(steps_, last->t_catch))
      e.tracking_error = (forward_kinematics(model_, s->q).p_WE - forward_kinematics(model_, s->q_ref).p_WE).norm();
  }
  if (touched_cup_) {
    e.contact_t = first_cup_.t;
    e.contact_speed = first_cup_.speed;
    if (const StepRecord* s = nearest(steps_, first_cup_.t)) {
      const EndEffector ee = forward_kinematics(model_, s->q);
      const Eigen::Vector3d d = s->ball_p - ee.p_WE;
      e.contact_offset = (d - d.dot(ee.n_W) * ee.n_W).norm();
    }
  }
  explain_cause(e);
  return e;
}

void explain_cause(Explanation& e) {
  const PlanEvent* last = e.last_accepted();
  const std::string within = " (the mouth allows " + cm(e.mouth_tolerance) + ")";
  if (e.outcome == Outcome::Caught) {
    e.cause = FailureCause::None;
    e.reason = "caught";
  } else if (e.outcome == Outcome::NumericalFailure) {
    e.cause = FailureCause::NumericalFailure;
    e.reason = "the simulation stopped being finite";
  } else if (last == nullptr) {
    e.cause = e.plans.empty() ? FailureCause::NoEstimate : FailureCause::NoFeasiblePlan;
    e.reason = e.plans.empty() ? "the estimator never had a fit to plan from"
                               : "the planner was called " + std::to_string(e.plans.size()) + " times and found no catch";
  } else if (last->error > e.mouth_tolerance) {
    char b[200];
    std::snprintf(b, sizeof b, "the last plan, made at %.3f s from an estimate %.0f ms old, put the catch point %s from "
                  "where the ball was at its catch time %.3f s", last->t, 1e3 * last->estimate_age,
                  cm(last->error).c_str(), last->t_catch);
    e.cause = FailureCause::EstimationError;
    e.reason = b + within;
  } else if (e.tracking_error > e.mouth_tolerance || e.outcome == Outcome::Late) {
    e.cause = FailureCause::TrackingError;
    e.reason = "at the catch the cup was " + cm(e.tracking_error) + " from where its references put it" + within;
  } else if (e.outcome == Outcome::BouncedOut) {
    char b[200];
    if (std::isfinite(e.retention_speed))
      std::snprintf(b, sizeof b, "the ball met the cup at a normal speed of %.2f m/s; the cup keeps it up to %.2f m/s",
                    e.contact_speed, e.retention_speed);
    else  // a cup with no modelled inside (a URDF's): no retention speed to hold it to
      std::snprintf(b, sizeof b, "the ball met the cup at a normal speed of %.2f m/s and left it", e.contact_speed);
    e.cause = FailureCause::BounceOut;
    e.reason = b;
  } else if (e.outcome == Outcome::HitRim) {
    e.cause = FailureCause::RimGeometry;
    e.reason = "plan and tracking within the mouth, the ball struck the rim " + cm(e.contact_offset) +
               " from the cup's axis";
  } else {
    e.cause = FailureCause::Missed;
    e.reason = "plan and tracking within the mouth, and the ball passed the cup";
  }
}

void print_explanation(const Explanation& e, std::ostream& out) {
  char line[200];
  out << "plans (t since release, s; the estimate's age; the catch; where the plan put it against the ball):\n";
  out << "      t   age ms  accepted   t_catch   lead s   error cm\n";
  for (const PlanEvent& p : e.plans) {
    std::snprintf(line, sizeof line, "%7.3f  %7.1f  %8s", p.t, p.estimate_age < 0 ? -1.0 : 1e3 * p.estimate_age,
                  p.accepted ? "yes" : "no");
    out << line;
    if (p.t_catch < 0) {
      out << "         -        -          -\n";  // no catch found
      continue;
    }
    std::snprintf(line, sizeof line, "  %8.3f  %7.3f  %9.2f\n", p.t_catch, p.lead, p.error < 0 ? -1.0 : 100.0 * p.error);
    out << line;
  }
  if (e.tracking_error >= 0) {
    std::snprintf(line, sizeof line, "tracking at the catch: the cup %.2f cm from its references' cup\n",
                  100.0 * e.tracking_error);
    out << line;
  } else {
    out << "tracking at the catch: no plan was accepted\n";
  }
  if (e.contact_t >= 0) {
    std::snprintf(line, sizeof line, "first contact with the cup: t = %.3f s, %.2f cm from its axis, normal speed %.2f m/s\n",
                  e.contact_t, 100.0 * e.contact_offset, e.contact_speed);
    out << line;
  } else {
    out << "first contact with the cup: none\n";
  }
  out << "impacts of the ball: " << e.bounces << "\n";
  out << "outcome: " << to_string(e.outcome) << "; cause: " << to_string(e.cause) << ": " << e.reason << "\n";
}

}  // namespace catchsim
