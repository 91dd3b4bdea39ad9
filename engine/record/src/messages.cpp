#include "catchsim/record/messages.hpp"

namespace catchsim {

using fields::Need;

void ObservationMessage::fields(fields::Archive& a) {
  a.number("t_measured", t_measured);
  a.number("t_available", t_available);
  a.vector3("p", p);
}

void EstimateMessage::fields(fields::Archive& a) {
  a.number("t", t);
  a.number("t_state", t_state);
  a.vector3("p", p);
  a.vector3("v", v);
  a.number("var_p", var_p, fields::non_negative());
  a.number("var_v", var_v, fields::non_negative());
  a.number("k_drag", k_drag);
  a.nested("fit", [&](fields::Archive& f) {
    f.vector3("a0", fit.a0);
    f.vector3("a1", fit.a1);
    f.vector3("a2", fit.a2);
  }, Need::Optional, &has_fit);
}

void PlanMessage::fields(fields::Archive& a) {
  a.number("t", t);
  a.text("status", status, Need::Required, {"success", "no_solution", "not_converged"});
  a.numbers("q_f", q_f.data(), kDof, fields::finite(), Need::Optional);
  a.number("t_f", t_f, fields::finite(), Need::Optional);
  a.number("cost", cost, fields::finite(), Need::Optional);
  a.number("compute_ms", compute_ms, fields::non_negative());
  a.integer("grid_samples", grid_samples, 0, 1LL << 31);
  a.integer("evaluated_samples", evaluated_samples, 0, 1LL << 31);
  a.integer("ik_solutions", ik_solutions, 0, 1LL << 31);
  a.integer("feasible_samples", feasible_samples, 0, 1LL << 31);
  a.integer("evaluations", evaluations, 0, 1LL << 31);
  a.boolean("accepted", accepted);
  a.number("t_active", t_active);
}

void OutcomeMessage::fields(fields::Archive& a) {
  a.text("outcome", outcome, Need::Required,
         {"caught", "no_plan", "late", "hit_rim", "bounced_out", "missed", "numerical_failure"});
  a.number("catch_time", catch_time);
  a.number("closest_distance", closest_distance);
  a.number("closest_time", closest_time);
  a.number("end_time", end_time);
  a.integer("plans", plans, 0, 1LL << 31);
  a.integer("plan_failures", plan_failures, 0, 1LL << 31);
  a.number("cost", cost);
  a.number("max_tracking_error", max_tracking_error);
  a.number("mean_plan_ms", mean_plan_ms);
  a.number("max_plan_ms", max_plan_ms);
}

OutcomeMessage OutcomeMessage::of(const TrialResult& r) {
  OutcomeMessage m;
  m.outcome = to_string(r.outcome);
  m.catch_time = r.catch_time;
  m.closest_distance = r.closest_distance;
  m.closest_time = r.closest_time;
  m.end_time = r.end_time;
  m.plans = r.plans;
  m.plan_failures = r.plan_failures;
  m.cost = r.cost;
  m.max_tracking_error = r.max_tracking_error;
  m.mean_plan_ms = r.mean_plan_ms;
  m.max_plan_ms = r.max_plan_ms;
  return m;
}

std::optional<OutcomeMessage> recorded_outcome(const replay::Replay& r) {
  const auto list = read_messages<OutcomeMessage>(r, replay::Topic::Outcome);
  if (list.empty()) return std::nullopt;
  return list.front().second;
}

}  // namespace catchsim
