#include "catchsim/planners/estimation.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "catchsim/robot/types.hpp"

namespace catchsim {

void EstimatorParams::fields(fields::Archive& a) {
  a.enumeration("model", model, {{"parabola", BallModel::Parabola}, {"drag", BallModel::Drag}});
  a.number("noise_sigma", noise_sigma, fields::above_up_to(0.0, 1.0));
  // Optional: files from before it had only motion capture, which reports no noise of its own.
  a.enumeration("observation_noise", observation_noise,
                {{"fixed", ObservationNoise::Fixed}, {"reported", ObservationNoise::Reported}}, fields::Need::Optional);
  a.number("accel_sigma", accel_sigma, fields::closed(0.0, 1e3));
  a.integer("buffer_size", buffer_size, 3, 100000);
  a.integer("min_states", min_states, 3, 100000);
  a.number("gravity", gravity, fields::closed(0.0, 100.0));
  a.number("fit_accel_prior_sigma", fit_accel_prior_sigma, fields::above_up_to(0.0, 1e3));
  // Optional: recordings made before it have none, and were made without a gate.
  a.number("gate", gate, fields::closed(0.0, 1e6), fields::Need::Optional);
  a.integer("release_window", release_window, 0, 1000, fields::Need::Optional);
  a.number("drag_prior_mean", drag_prior_mean, fields::closed(0.0, 1.0));
  a.number("drag_prior_sigma", drag_prior_sigma, fields::above_up_to(0.0, 1.0));
  a.number("drag_accel_sigma", drag_accel_sigma, fields::closed(0.0, 1e3));
  a.number("drag_fit_floor_z", drag_fit_floor_z, fields::closed(-10.0, 10.0));
  a.number("drag_fit_horizon", drag_fit_horizon, fields::above_up_to(0.0, 10.0));
}

void EstimatorParams::validate() const {
  fields::validate(fields::of(*this), "estimator");
  if (min_states > buffer_size)
    throw InputError("estimator: min_states: must be at most buffer_size = " + std::to_string(buffer_size) +
                         ", got " + std::to_string(min_states),
                     "estimator.min_states");
  if (release_window > 0 && release_window < 4)
    throw InputError("estimator: release_window: must be 0 (a known release) or at least 4 observations, got " +
                         std::to_string(release_window),
                     "estimator.release_window");
}

const char* to_string(BallModel model) {
  switch (model) {
    case BallModel::Parabola: return "parabola";
    case BallModel::Drag: return "drag";
  }
  return "unknown";
}

BallModel parse_ball_model(const std::string& name) {
  if (name == "parabola") return BallModel::Parabola;
  if (name == "drag") return BallModel::Drag;
  throw InputError("estimator: model: must be \"parabola\" or \"drag\", got \"" + name + "\"");
}

const char* to_string(ObserveStatus status) {
  switch (status) {
    case ObserveStatus::Accepted: return "accepted";
    case ObserveStatus::NonFinite: return "non-finite observation";
    case ObserveStatus::NotIncreasing: return "observation time not after the previous one";
    case ObserveStatus::Outlier: return "beyond the gate from the prediction";
    case ObserveStatus::AwaitingRelease: return "held until free flight is detected";
  }
  return "unknown";
}

double free_flight_chi2(const TimedPoint* points, int n, double gravity, double sigma, Eigen::Vector3d* p0_out,
                        Eigen::Vector3d* v0_out) {
  // Least squares of p - g t^2 / 2 = p0 + v0 t per axis.
  const double t0 = points[0].first;
  const Eigen::Vector3d g_W(0.0, 0.0, -gravity);
  double st = 0.0, stt = 0.0;
  Eigen::Vector3d sy = Eigen::Vector3d::Zero(), sty = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    const double tau = points[i].first - t0;
    const Eigen::Vector3d y = points[i].second - 0.5 * g_W * tau * tau;
    st += tau;
    stt += tau * tau;
    sy += y;
    sty += tau * y;
  }
  const double det = n * stt - st * st;
  const Eigen::Vector3d v0 = (n * sty - st * sy) / det, p0 = (sy - v0 * st) / n;
  double chi2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double tau = points[i].first - t0;
    chi2 += (points[i].second - 0.5 * g_W * tau * tau - p0 - v0 * tau).squaredNorm();
  }
  if (p0_out != nullptr) *p0_out = p0;
  if (v0_out != nullptr) *v0_out = v0;
  return chi2 / (sigma * sigma);
}

bool free_flight_accepts(double chi2, int n) {
  // The 99.9 % point of chi-square with k degrees of freedom (Wilson and Hilferty; z = 3.09).
  const double k = 3.0 * (n - 2), c = 2.0 / (9.0 * k);
  return chi2 <= k * std::pow(1.0 - c + 3.09 * std::sqrt(c), 3);
}

BallEstimator::BallEstimator(const EstimatorParams& params) : params_(params) {
  params_.validate();
  ring_.resize(static_cast<std::size_t>(params_.buffer_size));
  window_.resize(static_cast<std::size_t>(params_.release_window));
  window_sigma_.resize(window_.size());
}

void BallEstimator::reset() {
  head_ = 0;
  count_ = 0;
  have_first_ = false;
  refused_ = 0;
  released_ = false;
  window_count_ = 0;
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

double BallEstimator::noise_of(double sigma) const {
  return params_.observation_noise == ObservationNoise::Reported && sigma > 0.0 ? sigma : params_.noise_sigma;
}

ObserveStatus BallEstimator::observe(double t, const Eigen::Vector3d& z_W, double sigma) {
  if (!std::isfinite(t) || !z_W.allFinite() || !std::isfinite(sigma)) return ObserveStatus::NonFinite;
  if (released()) return track(t, z_W, sigma);
  const int n = params_.release_window;
  if (window_count_ > 0 && !(t > window_[static_cast<std::size_t>(window_count_ - 1)].first))
    return ObserveStatus::NotIncreasing;
  if (window_count_ == n) {
    std::rotate(window_.begin(), window_.begin() + 1, window_.end());
    std::rotate(window_sigma_.begin(), window_sigma_.begin() + 1, window_sigma_.end());
  } else {
    ++window_count_;
  }
  window_[static_cast<std::size_t>(window_count_ - 1)] = {t, z_W};
  window_sigma_[static_cast<std::size_t>(window_count_ - 1)] = noise_of(sigma);
  // The window's noisiest observation bounds its test: a free flight is not refused for it.
  const double window_sigma = *std::max_element(window_sigma_.begin(), window_sigma_.begin() + window_count_);
  if (window_count_ < n || !free_flight_accepts(free_flight_chi2(window_.data(), n, params_.gravity, window_sigma), n))
    return ObserveStatus::AwaitingRelease;
  released_ = true;
  ObserveStatus last = ObserveStatus::Accepted;
  for (int i = 0; i < n; ++i)
    last = track(window_[static_cast<std::size_t>(i)].first, window_[static_cast<std::size_t>(i)].second,
                 window_sigma_[static_cast<std::size_t>(i)]);
  return last;
}

ObserveStatus BallEstimator::track(double t, const Eigen::Vector3d& z_W, double sigma) {
  if (have_first_ && !(t > (has_state() ? x_.t : t_first_))) return ObserveStatus::NotIncreasing;

  const Eigen::Vector3d g_W(0.0, 0.0, -params_.gravity);
  r_ = noise_of(sigma) * noise_of(sigma);
  if (!have_first_) {
    t_first_ = t;
    r_first_ = r_;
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
    x_.var_p = r_;
    x_.var_v = (r_first_ + r_) / (dt * dt);
    p01_ = r_ / dt;
    if (params_.model == BallModel::Drag) start_drag(dt);
    push(x_);
    return ObserveStatus::Accepted;
  }

  const bool inside = params_.model == BallModel::Drag ? update_drag(t, z_W) : update_parabola(t, z_W);
  if (!inside) {
    if (++refused_ < EstimatorParams::kGateRestart) return ObserveStatus::Outlier;
    reset();
    return observe(t, z_W, sigma);  // with release detection, free flight is detected again first
  }
  refused_ = 0;
  push(x_);
  return ObserveStatus::Accepted;
}

bool BallEstimator::update_parabola(double t, const Eigen::Vector3d& z_W) {
  // Predict with gravity; the unmodelled acceleration enters as piecewise-constant white noise.
  const Eigen::Vector3d g_W(0.0, 0.0, -params_.gravity);
  const double r = r_;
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
  if (params_.gate > 0.0 && innovation.squaredNorm() / s > params_.gate) return false;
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
  return true;
}

namespace {

using Vector7d = Eigen::Matrix<double, 7, 1>;
using Matrix7d = Eigen::Matrix<double, 7, 7>;

/// d/dt [p, v, k] under gravity and quadratic drag.
Vector7d drag_rate(const Vector7d& x, double gravity) {
  const Eigen::Vector3d v = x.segment<3>(3);
  Vector7d d;
  d.head<3>() = v;
  d.segment<3>(3) = Eigen::Vector3d(0.0, 0.0, -gravity) - x(6) * v.norm() * v;
  d(6) = 0.0;
  return d;
}

/// One classical RK4 step of drag_rate.
Vector7d drag_rk4(const Vector7d& x, double h, double gravity) {
  const Vector7d k1 = drag_rate(x, gravity);
  const Vector7d k2 = drag_rate(x + 0.5 * h * k1, gravity);
  const Vector7d k3 = drag_rate(x + 0.5 * h * k2, gravity);
  const Vector7d k4 = drag_rate(x + h * k3, gravity);
  return x + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

/// Mocap intervals are 10 ms; longer gaps (dropouts, latency) are integrated in steps this long.
constexpr double kDragMaxStep = 0.01;

/// Integrates over dt (s, either sign).
Vector7d drag_propagate(Vector7d x, double dt, double gravity) {
  const int steps = std::max(1, static_cast<int>(std::ceil(std::abs(dt) / kDragMaxStep)));
  const double h = dt / steps;
  for (int i = 0; i < steps; ++i) x = drag_rk4(x, h, gravity);
  return x;
}

}  // namespace

void BallEstimator::start_drag(double dt) {
  xd_.head<3>() = x_.p_W;
  xd_.segment<3>(3) = x_.v_W;
  xd_(6) = params_.drag_prior_mean;
  pd_.setZero();
  pd_.block<3, 3>(0, 0).diagonal().setConstant(r_);
  pd_.block<3, 3>(0, 3).diagonal().setConstant(r_ / dt);
  pd_.block<3, 3>(3, 0).diagonal().setConstant(r_ / dt);
  pd_.block<3, 3>(3, 3).diagonal().setConstant((r_first_ + r_) / (dt * dt));
  pd_(6, 6) = params_.drag_prior_sigma * params_.drag_prior_sigma;
}

bool BallEstimator::update_drag(double t, const Eigen::Vector3d& z_W) {
  const double dt = t - x_.t;
  // Linearised transition about the prior mean: F = I + A dt + A^2 dt^2 / 2 for the Jacobian A of
  // drag_rate, enough for 10 ms steps at these speeds.
  const Eigen::Vector3d v = xd_.segment<3>(3);
  const double speed = v.norm();
  Matrix7d a = Matrix7d::Zero();
  a.block<3, 3>(0, 3).setIdentity();
  Eigen::Matrix3d dv_dv = -xd_(6) * speed * Eigen::Matrix3d::Identity();
  if (speed > 0.0) dv_dv -= xd_(6) / speed * v * v.transpose();
  a.block<3, 3>(3, 3) = dv_dv;
  a.block<3, 1>(3, 6) = -speed * v;
  const Matrix7d f = Matrix7d::Identity() + a * dt + 0.5 * (a * a) * (dt * dt);

  Matrix7d q = Matrix7d::Zero();
  const double qa = params_.drag_accel_sigma * params_.drag_accel_sigma;
  const double dt2 = dt * dt;
  q.block<3, 3>(0, 0).diagonal().setConstant(0.25 * qa * dt2 * dt2);
  q.block<3, 3>(0, 3).diagonal().setConstant(0.5 * qa * dt2 * dt);
  q.block<3, 3>(3, 0).diagonal().setConstant(0.5 * qa * dt2 * dt);
  q.block<3, 3>(3, 3).diagonal().setConstant(qa * dt2);

  const Vector7d x_pred = drag_propagate(xd_, dt, params_.gravity);
  const Matrix7d p_pred = f * pd_ * f.transpose() + q;
  const double r = r_;
  const Eigen::Matrix3d s = p_pred.block<3, 3>(0, 0) + r * Eigen::Matrix3d::Identity();
  const Eigen::Vector3d innovation = z_W - x_pred.head<3>();
  if (params_.gate > 0.0 && innovation.dot(s.llt().solve(innovation)) > params_.gate) return false;
  xd_ = x_pred;
  pd_ = p_pred;

  // Update with H = [I 0 0], in Joseph form so the covariance stays symmetric positive definite.
  const Eigen::Matrix<double, 7, 3> gain =
      pd_.block<7, 3>(0, 0) * s.llt().solve(Eigen::Matrix3d::Identity());
  xd_ += gain * (z_W - xd_.head<3>());
  Matrix7d i_kh = Matrix7d::Identity();
  i_kh.block<7, 3>(0, 0) -= gain;
  pd_ = i_kh * pd_ * i_kh.transpose() + r * gain * gain.transpose();
  pd_ = 0.5 * (pd_ + pd_.transpose()).eval();

  x_.t = t;
  x_.p_W = xd_.head<3>();
  x_.v_W = xd_.segment<3>(3);
  x_.var_p = pd_.block<3, 3>(0, 0).trace() / 3.0;
  x_.var_v = pd_.block<3, 3>(3, 3).trace() / 3.0;
  return true;
}

double BallEstimator::drag_estimate() const {
  return params_.model == BallModel::Drag && has_state() ? xd_(6) : 0.0;
}

BallParabola BallEstimator::fit(double t_now) const {
  if (!std::isfinite(t_now))
    throw InputError("estimator: fit time must be finite, got " + format_value(t_now));
  if (!has_fit()) throw std::logic_error("BallEstimator::fit() before min_states filtered states");
  return params_.model == BallModel::Drag ? fit_drag(t_now) : fit_parabola(t_now);
}

BallParabola BallEstimator::fit_drag(double t_now) const {
  // Least squares of Eqn 2 to the predicted positions every 10 ms from t_now until the ball
  // reaches the floor height or the horizon. Over the ~0.5 s that remain when it matters, the
  // parabola closest to a drag flight is within a millimetre of it, whereas extrapolating the
  // current acceleration misses drag's change along the way.
  Vector7d x = xd_;
  if (t_now != x_.t) x = drag_propagate(x, t_now - x_.t, params_.gravity);
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d rhs = Eigen::Matrix3d::Zero();
  const int max_samples = std::max(3, static_cast<int>(std::ceil(params_.drag_fit_horizon / kDragMaxStep)) + 1);
  for (int j = 0; j < max_samples; ++j) {
    const double tau = j * kDragMaxStep;
    const Eigen::Vector3d row(tau * tau, tau, 1.0);
    normal += row * row.transpose();
    rhs += row * x.head<3>().transpose();
    if (j >= 2 && x(2) < params_.drag_fit_floor_z) break;
    x = drag_rk4(x, kDragMaxStep, params_.gravity);
  }
  const Eigen::Matrix3d c = normal.ldlt().solve(rhs);
  BallParabola b;
  b.a0 = c.row(0).transpose();
  b.a1 = c.row(1).transpose();
  b.a2 = c.row(2).transpose();
  return b;
}

BallParabola BallEstimator::fit_parabola(double t_now) const {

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
