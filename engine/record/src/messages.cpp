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

std::optional<TrialSummary> recorded_outcome(const replay::Replay& r) {
  const auto list = read_messages<TrialSummary>(r, replay::Topic::Outcome);
  if (list.empty()) return std::nullopt;
  return list.front().second;
}

}  // namespace catchsim
