#include "catchsim/sim/mocap.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "catchsim/robot/types.hpp"

namespace catchsim {

void MocapParams::fields(fields::Archive& a) {
  a.number("rate_hz", rate_hz, fields::above_up_to(0.0, 1e4));
  a.number("noise_sigma", noise_sigma, fields::closed(0.0, 1.0));
  a.number("latency", latency, fields::closed(0.0, 2.0));
  a.number("dropout", dropout, fields::closed(0.0, 1.0));
  // Optional: recordings made before them have none, and were made without them.
  a.number("dropout_burst", dropout_burst, fields::closed(0.0, 1e6), fields::Need::Optional);
  a.number("outlier_rate", outlier_rate, fields::closed(0.0, 1.0), fields::Need::Optional);
  a.number("outlier_distance", outlier_distance, fields::closed(0.0, 100.0), fields::Need::Optional);
  a.number("timestamp_jitter", timestamp_jitter, fields::closed(0.0, 1.0), fields::Need::Optional);
  a.number("occlusion_after_release", occlusion_after_release, fields::closed(0.0, 100.0), fields::Need::Optional);
  a.number("occlusion_near_cup", occlusion_near_cup, fields::closed(0.0, 100.0), fields::Need::Optional);
  a.vector3("bias", bias_W, fields::closed(-1.0, 1.0));
}

void MocapParams::validate() const {
  fields::validate(fields::of(*this), "mocap");
  if (dropout_burst > 0.0 && dropout_burst < 1.0)
    throw InputError("mocap.dropout_burst: must be 0 (independent) or at least 1 sample, got " +
                         format_value(dropout_burst),
                     "mocap.dropout_burst");
  if (timestamp_jitter > 0.1 / rate_hz)
    throw InputError("mocap.timestamp_jitter: must be at most a tenth of the sample period (" +
                     format_value(0.1 / rate_hz) + " s at " + format_value(rate_hz) + " Hz), got " +
                         format_value(timestamp_jitter),
                     "mocap.timestamp_jitter");
}

MocapSensor::MocapSensor(const MocapParams& params, std::uint64_t seed, std::uint64_t trial_index)
    : params_(params),
      rng_(seed, trial_index, /*stream=*/1),
      ghost_rng_(seed, trial_index, /*stream=*/3),
      stamp_rng_(seed, trial_index, /*stream=*/4),
      hand_rng_(seed, trial_index, /*stream=*/5) {
  params_.validate();
}

double MocapSensor::next_sample_time() const {
  return static_cast<double>(next_k_) / params_.rate_hz;
}

bool MocapSensor::sample_due(double t_s) const { return next_sample_time() <= t_s + kDueTolerance; }

void MocapSensor::draw_sample(double& u_dropout, Eigen::Vector3d& noise) {
  // A fixed number of draws per sample keeps sample k on the same draws whatever happened before.
  u_dropout = rng_.uniform();
  for (int i = 0; i < 3; ++i) noise[i] = params_.noise_sigma * rng_.normal();
}

std::optional<MocapObservation> MocapSensor::observe(const Eigen::Vector3d& p_true_W, double t_s,
                                                     double cup_distance) {
  if (!std::isfinite(t_s))
    throw InputError("mocap: observation time must be finite, got " + format_value(t_s));
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(p_true_W[i]))
      throw InputError("mocap: true position[" + std::to_string(i) + "] must be finite, got " +
                       format_value(p_true_W[i]));
  if (std::isnan(cup_distance)) throw InputError("mocap: the ball's cup distance must not be NaN");
  if (!sample_due(t_s))
    throw InputError("mocap: no sample due at t = " + format_value(t_s) + " s; the next is at " +
                     format_value(next_sample_time()) + " s");

  // The latest sample due; never behind next_k_, whatever the rounding of the product.
  auto k_due = static_cast<std::uint64_t>(std::floor((t_s + kDueTolerance) * params_.rate_hz));
  if (k_due < next_k_) k_due = next_k_;
  double u_dropout = 0.0;
  Eigen::Vector3d noise;
  double u_ghost = 0.0;
  Eigen::Vector3d dir;
  for (; next_k_ < k_due; ++next_k_) {  // skipped samples, the burst chain stepped through them
    draw_sample(u_dropout, noise);
    draw_ghost(u_ghost, dir);
    (void)stamp_rng_.normal();
    (void)lost(u_dropout);
  }
  return take(p_true_W, t_s, cup_distance);
}

std::optional<MocapObservation> MocapSensor::observe_recorded(const Eigen::Vector3d& p_W, double t_s,
                                                              double cup_distance) {
  if (!std::isfinite(t_s) || !p_W.allFinite())
    throw InputError("mocap: a recorded sample must be finite, got t = " + format_value(t_s));
  if (std::isnan(cup_distance)) throw InputError("mocap: the ball's cup distance must not be NaN");
  if (!(t_s > last_recorded_))
    throw InputError("mocap: recorded sample at t = " + format_value(t_s) + " s does not follow " +
                     format_value(last_recorded_) + " s");
  last_recorded_ = t_s;
  return take(p_W, t_s, cup_distance);
}

std::optional<MocapObservation> MocapSensor::take(const Eigen::Vector3d& p_W, double t_s, double cup_distance) {
  double u_dropout = 0.0;
  Eigen::Vector3d noise;
  double u_ghost = 0.0;
  Eigen::Vector3d dir;
  draw_sample(u_dropout, noise);
  draw_ghost(u_ghost, dir);
  const double stamp_error = params_.timestamp_jitter * stamp_rng_.normal();
  ++next_k_;
  // The chain steps through occluded samples too: occlusion hides the ball whatever the burst state.
  const bool dropped = lost(u_dropout);
  if (dropped || t_s < params_.occlusion_after_release - kDueTolerance || cup_distance < params_.occlusion_near_cup)
    return std::nullopt;

  MocapObservation obs;
  const double bound = 0.45 / params_.rate_hz;
  obs.t_measured = params_.timestamp_jitter > 0.0 ? t_s + std::clamp(stamp_error, -bound, bound) : t_s;
  obs.t_available = t_s + params_.latency;
  obs.p_W = p_W + params_.bias_W + noise;
  if (u_ghost < params_.outlier_rate && dir.norm() > 0.0) obs.p_W += params_.outlier_distance * dir.normalized();
  return obs;
}

MocapObservation MocapSensor::observe_hand(const Eigen::Vector3d& p_true_W, double t_s) {
  if (!std::isfinite(t_s) || !(t_s < 0.0))
    throw InputError("mocap: a sample in the hand must be before release (t < 0), got t = " + format_value(t_s));
  if (!p_true_W.allFinite()) throw InputError("mocap: the hand's position must be finite");
  MocapObservation obs;
  obs.t_measured = t_s;
  obs.t_available = t_s + params_.latency;
  obs.p_W = p_true_W + params_.bias_W;
  for (int i = 0; i < 3; ++i) obs.p_W[i] += params_.noise_sigma * hand_rng_.normal();
  return obs;
}

void MocapSensor::draw_ghost(double& u_ghost, Eigen::Vector3d& direction) {
  // Four draws a sample, on their own stream; the direction is uniform on the sphere.
  u_ghost = ghost_rng_.uniform();
  for (int i = 0; i < 3; ++i) direction[i] = ghost_rng_.normal();
}

bool MocapSensor::lost(double u) {
  if (params_.dropout_burst == 0.0) return u < params_.dropout;
  // A two-state chain with mean run length L and long-run share p lost: leave a burst with 1/L,
  // enter one with p / (L (1 - p)).
  if (params_.dropout >= 1.0) return true;
  const double leave = 1.0 / params_.dropout_burst;
  const double enter = std::min(1.0, params_.dropout * leave / (1.0 - params_.dropout));
  in_burst_ = in_burst_ ? u >= leave : u < enter;
  return in_burst_;
}

}  // namespace catchsim
