#include "catchsim/planners/estimation.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>
#include <string>

#include "catchsim/robot/types.hpp"

namespace catchsim {

void EstimatorParams::validate() const {
  auto non_negative = [](const char* name, double v) {
    if (!std::isfinite(v) || v < 0.0)
      throw InputError(std::string("estimator: ") + name + " must be finite and >= 0, got " +
                       format_value(v));
  };
  if (!std::isfinite(noise_sigma) || !(noise_sigma > 0.0))
    throw InputError("estimator: noise_sigma must be finite and > 0, got " +
                     format_value(noise_sigma));
  non_negative("accel_sigma", accel_sigma);
  non_negative("gravity", gravity);
  if (!std::isfinite(fit_accel_prior_sigma) || !(fit_accel_prior_sigma > 0.0))
    throw InputError("estimator: fit_accel_prior_sigma must be finite and > 0, got " +
                     format_value(fit_accel_prior_sigma));
  if (buffer_size < 3)
    throw InputError("estimator: buffer_size must be >= 3, got " + std::to_string(buffer_size));
  if (min_states < 3 || min_states > buffer_size)
    throw InputError("estimator: min_states must be in [3, buffer_size = " +
                     std::to_string(buffer_size) + "], got " + std::to_string(min_states));
}

const char* to_string(ObserveStatus status) {
  switch (status) {
    case ObserveStatus::Accepted: return "accepted";
    case ObserveStatus::NonFinite: return "non-finite observation";
    case ObserveStatus::NotIncreasing: return "observation time not after the previous one";
  }
  return "unknown";
}

BallEstimator::BallEstimator(const EstimatorParams& params) : params_(params) {
  params_.validate();
  ring_.resize(static_cast<std::size_t>(params_.buffer_size));
}

void BallEstimator::reset() {
  head_ = 0;
  count_ = 0;
  have_first_ = false;
}

const BallState& BallEstimator::state() const {
  if (!has_state()) throw std::logic_error("BallEstimator::state() before two observations");
  return x_;
}

const BallState& BallEstimator::buffered_state(int i) const {
  const int n = buffered_states();
  if (i < 0 || i >= n) throw std::out_of_range("BallEstimator::buffered_state: index out of range");
  return ring_[static_cast<std::size_t>((head_ - n + i + params_.buffer_size) %
                                        params_.buffer_size)];
}

void BallEstimator::push(const BallState& s) {
  ring_[static_cast<std::size_t>(head_)] = s;
  head_ = (head_ + 1) % params_.buffer_size;
  if (count_ < params_.buffer_size) ++count_;
}

ObserveStatus BallEstimator::observe(double t, const Eigen::Vector3d& z_W) {
  if (!std::isfinite(t) || !z_W.allFinite()) return ObserveStatus::NonFinite;
  if (have_first_ && !(t > (has_state() ? x_.t : t_first_))) return ObserveStatus::NotIncreasing;

  const Eigen::Vector3d g_W(0.0, 0.0, -params_.gravity);
  const double r = params_.noise_sigma * params_.noise_sigma;
  if (!have_first_) {
    t_first_ = t;
    p_first_W_ = z_W;
    have_first_ = true;
    return ObserveStatus::Accepted;
  }

  if (!has_state()) {
    // Two-point start: exact for a noise-free parabola, with the covariance of the difference.
    const double dt = t - t_first_;
    x_.t = t;
    x_.p_W = z_W;
    x_.v_W = (z_W - p_first_W_) / dt + 0.5 * g_W * dt;
    x_.var_p = r;
    x_.var_v = 2.0 * r / (dt * dt);
    p01_ = r / dt;
    push(x_);
    return ObserveStatus::Accepted;
  }

  // Predict with gravity; the unmodelled acceleration enters as piecewise-constant white noise.
  const double dt = t - x_.t;
  const double qa = params_.accel_sigma * params_.accel_sigma;
  const double dt2 = dt * dt;
  Eigen::Vector3d p_W = x_.p_W + x_.v_W * dt + 0.5 * g_W * dt2;
  Eigen::Vector3d v_W = x_.v_W + g_W * dt;
  double pp = x_.var_p + 2.0 * dt * p01_ + dt2 * x_.var_v + 0.25 * qa * dt2 * dt2;
  double pv = p01_ + dt * x_.var_v + 0.5 * qa * dt2 * dt;
  double vv = x_.var_v + qa * dt2;

  // Update with H = [1 0]; the same gain serves all three axes.
  const double s = pp + r;
  const double k_p = pp / s, k_v = pv / s;
  const Eigen::Vector3d innovation = z_W - p_W;
  p_W += k_p * innovation;
  v_W += k_v * innovation;
  vv -= k_v * pv;
  pv -= k_p * pv;
  pp -= k_p * pp;

  x_.t = t;
  x_.p_W = p_W;
  x_.v_W = v_W;
  x_.var_p = pp;
  x_.var_v = vv;
  p01_ = pv;
  push(x_);
  return ObserveStatus::Accepted;
}

BallParabola BallEstimator::fit(double t_now) const {
  if (!std::isfinite(t_now))
    throw InputError("estimator: fit time must be finite, got " + format_value(t_now));
  if (!has_fit()) throw std::logic_error("BallEstimator::fit() before min_states filtered states");

  // Weighted least squares per axis for c = (a0, a1, a2) in b(tau) = a0 tau^2 + a1 tau + a2, tau =
  // t - t_now. Each filtered state contributes its position row [tau^2, tau, 1] and its velocity
  // row [2 tau, 1, 0], weighted by the filter's variances. The velocities carry the filter's
  // history from before the 0.3 s buffer and constrain a0 better than the curvature of 30 noisy
  // positions (mean catch-point error 0.3 s ahead at sigma 2 mm: 11 mm jointly, 17 mm from
  // positions alone). a0 stays free, so drag is absorbed as the paper says, up to a weak prior
  // 2 a0 ~ N(-g z, fit_accel_prior_sigma^2) that keeps a short buffer well posed.
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d rhs = Eigen::Matrix3d::Zero();  // column j: axis j
  const int n = buffered_states();
  for (int i = 0; i < n; ++i) {
    const BallState& s = buffered_state(i);
    const double tau = s.t - t_now;
    const Eigen::Vector3d row_p(tau * tau, tau, 1.0), row_v(2.0 * tau, 1.0, 0.0);
    const double w_p = 1.0 / s.var_p, w_v = 1.0 / s.var_v;
    normal += w_p * row_p * row_p.transpose() + w_v * row_v * row_v.transpose();
    rhs += w_p * row_p * s.p_W.transpose() + w_v * row_v * s.v_W.transpose();
  }
  // Prior on a0 = (2 a0) / 2 with std fit_accel_prior_sigma / 2.
  const double w_a0 = 4.0 / (params_.fit_accel_prior_sigma * params_.fit_accel_prior_sigma);
  normal(0, 0) += w_a0;
  rhs.row(0) += w_a0 * Eigen::RowVector3d(0.0, 0.0, -0.5 * params_.gravity);

  const Eigen::Matrix3d c = normal.ldlt().solve(rhs);
  BallParabola b;
  b.a0 = c.row(0).transpose();
  b.a1 = c.row(1).transpose();
  b.a2 = c.row(2).transpose();
  return b;
}

}  // namespace catchsim
