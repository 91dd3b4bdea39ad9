#include "catchsim/robot/trapezoid.hpp"

#include <algorithm>
#include <cmath>

namespace catchsim {
namespace {

// Position slack, relative to the magnitudes involved, with which plan_ramp accepts the end points
// that reach_interval produces.
constexpr double kRelTol = 1e-12;

/// Displacement of a ramp from v0 to v over duration t (Eqn 5 solved for q_f - q0).
double ramp_displacement(double v0, double v, double t, double a_max) {
  const double t_a = std::abs(v - v0) / a_max;
  return 0.5 * (v + v0) * t_a + v * (t - t_a);
}

/// A ramp from (q0, v0) that accelerates at +-a to cruise at v_cruise; no match phase yet.
Ramp accelerating_ramp(double q0, double v0, double v_cruise, double t_f, double a) {
  Ramp r;
  r.q0 = q0;
  r.v0 = v0;
  r.t_final = t_f;
  r.v_cruise = v_cruise;
  r.accel = v_cruise > v0 ? a : (v_cruise < v0 ? -a : 0.0);
  r.t_accel = std::min(std::abs(v_cruise - v0) / a, t_f);
  return r;
}

}  // namespace

const char* to_string(RampStatus status) {
  switch (status) {
    case RampStatus::Ok: return "ok";
    case RampStatus::NoRealSolution: return "no_real_solution";
    case RampStatus::CruiseTooFast: return "cruise_too_fast";
    case RampStatus::InvalidInput: return "invalid_input";
  }
  return "unknown";
}

double Ramp::position(double t) const {
  if (t <= 0.0) return q0;
  if (t <= t_accel) return q0 + v0 * t + 0.5 * accel * t * t;
  const double q_a = q0 + v0 * t_accel + 0.5 * accel * t_accel * t_accel;
  if (t <= t_match) return q_a + v_cruise * (t - t_accel);
  const double u = t - t_match;
  return q_a + v_cruise * (t - t_accel) + 0.5 * accel_match * u * u;
}

double Ramp::velocity(double t) const {
  if (t <= 0.0) return v0;
  if (t <= t_accel) return v0 + accel * t;
  if (t <= t_match) return v_cruise;
  return v_cruise + accel_match * (t - t_match);
}

double Ramp::acceleration(double t) const {
  if (t > 0.0 && t < t_accel) return accel;
  return t > t_match && t < t_final ? accel_match : 0.0;
}

RampResult plan_ramp(double q0, double v0, double q_f, double t_f, const JointLimits& limits) {
  RampResult out;
  if (!std::isfinite(q0) || !std::isfinite(v0) || !std::isfinite(q_f) || !std::isfinite(t_f) ||
      !(t_f > 0.0))
    return out;
  const double a = limits.qdd_max;
  // Feasibility is decided on positions, where reach_interval's end points are exact up to an
  // absolute rounding slack; deciding it on the root instead would reject them, because near
  // t_a = t_f the square root turns 1e-16 in position into 1e-8 in velocity.
  const ReachInterval reach = reach_interval(q0, v0, t_f, limits);
  const double slack = kRelTol * (1.0 + std::abs(q0) + std::abs(q_f));
  const bool empty = reach.v_lo > reach.v_hi;
  if (empty || q_f > reach.hi + slack || q_f < reach.lo - slack) {
    const bool above = empty ? v0 > 0.0 : q_f > reach.hi;
    const bool capped = above ? v0 + a * t_f > limits.qd_max : v0 - a * t_f < -limits.qd_max;
    out.status = capped ? RampStatus::CruiseTooFast : RampStatus::NoRealSolution;
    return out;
  }
  // Accelerate when the target lies beyond where the current velocity would carry the joint; the
  // smaller root of Eqn 5 keeps 0 <= t_a <= t_f (the larger one would need t_a > t_f).
  const double excess = (q_f - q0) - v0 * t_f;
  const double sign = excess >= 0.0 ? 1.0 : -1.0;
  const double aT = a * t_f;
  const double disc = std::max(0.0, aT * aT - 2.0 * a * std::abs(excess));
  const double dv = std::min(aT - std::sqrt(disc), aT);
  const double v_f = std::clamp(v0 + sign * dv, reach.v_lo, reach.v_hi);
  out.status = RampStatus::Ok;
  out.ramp = accelerating_ramp(q0, v0, v_f, t_f, a);
  Ramp& r = out.ramp;
  // Cruise so that q(t_f) = q_f exactly, absorbing rounding in the root, as long as that stays
  // within qd_max and the cruise is long enough for the division not to amplify the rounding.
  if (t_f - r.t_accel > 1e-6 * t_f) {
    const double q_a = q0 + v0 * r.t_accel + 0.5 * r.accel * r.t_accel * r.t_accel;
    const double v = (q_f - q_a) / (t_f - r.t_accel);
    if (std::abs(v) <= limits.qd_max) r.v_cruise = v;
  }
  return out;
}

ReachInterval reach_interval(double q0, double v0, double t_f, const JointLimits& limits) {
  const double a = limits.qdd_max;
  ReachInterval r;
  r.v_hi = std::min(limits.qd_max, v0 + a * t_f);
  r.v_lo = std::max(-limits.qd_max, v0 - a * t_f);
  if (r.v_lo > r.v_hi) return r;
  r.lo = q0 + ramp_displacement(v0, r.v_lo, t_f, a);
  r.hi = q0 + ramp_displacement(v0, r.v_hi, t_f, a);
  return r;
}

namespace {

/// The matched ramp's displacement D(c) for cruise velocity c (matched_reach_interval's formula).
double matched_displacement(double v0, double c, double v_f, double t, double a) {
  const double up = c - v0, down = v_f - c;
  return c * t - up * std::abs(up) / (2.0 * a) + down * std::abs(down) / (2.0 * a);
}

/// The feasible cruise velocities of a matched ramp; lo > hi when there are none.
void matched_cruise_bounds(double v0, double v_f, double t_f, const JointLimits& limits, double& lo, double& hi) {
  const double aT = limits.qdd_max * t_f;
  lo = std::max(-limits.qd_max, 0.5 * (v0 + v_f - aT));
  hi = std::min(limits.qd_max, 0.5 * (v0 + v_f + aT));
  if (matched_velocity_capped(v0, v_f, t_f, limits)) hi = lo - 1.0;
}

}  // namespace

ReachInterval matched_reach_interval(double q0, double v0, double v_f, double t_f, const JointLimits& limits) {
  ReachInterval r;
  if (!std::isfinite(q0) || !std::isfinite(v0) || !std::isfinite(v_f) || !(t_f > 0.0)) return r;
  matched_cruise_bounds(v0, v_f, t_f, limits, r.v_lo, r.v_hi);
  if (r.v_lo > r.v_hi) return r;
  r.lo = q0 + matched_displacement(v0, r.v_lo, v_f, t_f, limits.qdd_max);
  r.hi = q0 + matched_displacement(v0, r.v_hi, v_f, t_f, limits.qdd_max);
  return r;
}

RampResult plan_matched_ramp(double q0, double v0, double q_f, double v_f, double t_f, const JointLimits& limits) {
  RampResult out;
  if (!std::isfinite(q0) || !std::isfinite(v0) || !std::isfinite(q_f) || !std::isfinite(v_f) ||
      !std::isfinite(t_f) || !(t_f > 0.0))
    return out;
  const double a = limits.qdd_max;
  const ReachInterval reach = matched_reach_interval(q0, v0, v_f, t_f, limits);
  const double slack = kRelTol * (1.0 + std::abs(q0) + std::abs(q_f));
  if (reach.v_lo > reach.v_hi || q_f > reach.hi + slack || q_f < reach.lo - slack) {
    const bool capped = std::abs(v_f) > limits.qd_max || (q_f > reach.hi ? v0 + a * t_f > limits.qd_max
                                                                          : v0 - a * t_f < -limits.qd_max);
    out.status = capped ? RampStatus::CruiseTooFast : RampStatus::NoRealSolution;
    return out;
  }
  // D(c) is monotone and piecewise quadratic: bisection to the last bit of c is exact enough (the
  // position's error is the cruise's duration times c's) and has no case analysis to get wrong.
  double lo = reach.v_lo, hi = reach.v_hi;
  const double target = q_f - q0;
  for (int k = 0; k < 200 && lo < hi; ++k) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (matched_displacement(v0, mid, v_f, t_f, a) < target ? lo : hi) = mid;
  }
  const double c = std::abs(matched_displacement(v0, lo, v_f, t_f, a) - target) <=
                           std::abs(matched_displacement(v0, hi, v_f, t_f, a) - target)
                       ? lo
                       : hi;
  out.status = RampStatus::Ok;
  out.ramp = accelerating_ramp(q0, v0, c, t_f, a);
  Ramp& r = out.ramp;
  r.accel_match = v_f > c ? a : (v_f < c ? -a : 0.0);
  r.t_match = std::max(t_f - std::abs(v_f - c) / a, r.t_accel);
  return out;
}

double StopRamp::position(double t) const {
  const double s = std::clamp(t, 0.0, t_stop);
  return q0 + v0 * s + 0.5 * decel * s * s;
}

double StopRamp::velocity(double t) const {
  if (t >= t_stop) return 0.0;
  return v0 + decel * std::max(t, 0.0);
}

double StopRamp::acceleration(double t) const { return t >= 0.0 && t < t_stop ? decel : 0.0; }

StopRamp plan_stop(double q, double v, const JointLimits& limits) {
  StopRamp s;
  s.q0 = q;
  s.v0 = v;
  s.decel = v > 0.0 ? -limits.qdd_max : (v < 0.0 ? limits.qdd_max : 0.0);
  s.t_stop = std::abs(v) / limits.qdd_max;
  return s;
}

std::array<StopRamp, kDof> plan_soft_stop(const RobotModel& model, const JointVector& q, const JointVector& qd,
                                          double softness) {
  double t_min = 0.0;
  for (int i = 0; i < kDof; ++i) t_min = std::max(t_min, std::abs(qd[i]) / model.limits(i).qdd_max);
  double t_stop = softness > 0.0 ? t_min / std::min(softness, 1.0) : t_min;
  for (int i = 0; i < kDof; ++i) {
    // Travel in the stop is qd T / 2: the room to the limit ahead bounds T.
    const JointLimits& l = model.limits(i);
    const double room = qd[i] > 0.0 ? l.q_max - q[i] : l.q_min - q[i];
    if (qd[i] != 0.0 && room / qd[i] >= 0.0) t_stop = std::min(t_stop, 2.0 * room / qd[i]);
  }
  t_stop = std::max(t_stop, t_min);
  std::array<StopRamp, kDof> stops;
  for (int i = 0; i < kDof; ++i) {
    StopRamp& s = stops[static_cast<std::size_t>(i)];
    s.q0 = q[i];
    s.v0 = qd[i];
    s.t_stop = t_stop;
    s.decel = t_stop > 0.0 ? -qd[i] / t_stop : 0.0;
  }
  return stops;
}

void CatchTrajectory::sample(double t, JointVector& q, JointVector& qd, JointVector& qdd) const {
  for (int i = 0; i < kDof; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (t <= t_final) {
      q[i] = ramps[k].position(t);
      qd[i] = ramps[k].velocity(t);
      qdd[i] = ramps[k].acceleration(t);
    } else {
      q[i] = stops[k].position(t - t_final);
      qd[i] = stops[k].velocity(t - t_final);
      qdd[i] = stops[k].acceleration(t - t_final);
    }
  }
}

std::array<StopRamp, kDof> plan_stops(const RobotModel& model, const JointVector& q, const JointVector& qd,
                                      double softness) {
  if (softness > 0.0) return plan_soft_stop(model, q, qd, softness);
  std::array<StopRamp, kDof> stops;
  for (int i = 0; i < kDof; ++i) stops[static_cast<std::size_t>(i)] = plan_stop(q[i], qd[i], model.limits(i));
  return stops;
}

bool stops_within_limits(const RobotModel& model, const std::array<StopRamp, kDof>& stops) {
  for (int i = 0; i < kDof; ++i) {
    const double q = stops[static_cast<std::size_t>(i)].final_position();
    if (q < model.limits(i).q_min || q > model.limits(i).q_max) return false;
  }
  return true;
}

void CatchTrajectory::stop_at(double t, const RobotModel& model) {
  if (!(t < t_final)) return;
  JointVector q, qd, qdd;
  sample(t, q, qd, qdd);
  t_final = std::max(t, 0.0);
  stops = plan_stops(model, q, qd, softness);
}

bool CatchTrajectory::stops_within_limits(const RobotModel& model) const {
  return catchsim::stops_within_limits(model, stops);
}

CatchTrajectoryResult plan_catch_trajectory(const RobotModel& model, const JointVector& q0,
                                            const JointVector& qd0, const JointVector& q_f,
                                            double t_f, const JointVector* qd_f, double softness) {
  CatchTrajectoryResult out;
  out.trajectory.t_final = t_f;
  out.trajectory.softness = softness;
  JointVector v_end;
  for (int i = 0; i < kDof; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const RampResult r = qd_f != nullptr ? plan_matched_ramp(q0[i], qd0[i], q_f[i], (*qd_f)[i], t_f, model.limits(i))
                                         : plan_ramp(q0[i], qd0[i], q_f[i], t_f, model.limits(i));
    if (r.status != RampStatus::Ok) {
      out.status = r.status;
      out.failed_joint = i;
      return out;
    }
    out.trajectory.ramps[k] = r.ramp;
    v_end[i] = r.ramp.final_velocity();
  }
  out.trajectory.stops = plan_stops(model, q_f, v_end, softness);
  out.status = RampStatus::Ok;
  return out;
}

}  // namespace catchsim
