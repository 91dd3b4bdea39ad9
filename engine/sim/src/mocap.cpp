#include "catchsim/sim/mocap.hpp"

#include <cmath>
#include <string>

#include "catchsim/robot/types.hpp"

namespace catchsim {

void MocapParams::fields(fields::Archive& a) {
  a.number("rate_hz", rate_hz, fields::positive());
  a.number("noise_sigma", noise_sigma, fields::non_negative());
  a.number("latency", latency, fields::non_negative());
  a.number("dropout", dropout, fields::closed(0.0, 1.0));
  a.vector3("bias", bias_W, fields::closed(-1.0, 1.0));
}

void MocapParams::validate() const { fields::validate(fields::of(*this), "mocap"); }

MocapSensor::MocapSensor(const MocapParams& params, std::uint64_t seed, std::uint64_t trial_index)
    : params_(params), rng_(seed, trial_index, /*stream=*/1) {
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

std::optional<MocapObservation> MocapSensor::observe(const Eigen::Vector3d& p_true_W, double t_s) {
  if (!std::isfinite(t_s))
    throw InputError("mocap: observation time must be finite, got " + format_value(t_s));
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(p_true_W[i]))
      throw InputError("mocap: true position[" + std::to_string(i) + "] must be finite, got " +
                       format_value(p_true_W[i]));
  if (!sample_due(t_s))
    throw InputError("mocap: no sample due at t = " + format_value(t_s) + " s; the next is at " +
                     format_value(next_sample_time()) + " s");

  // The latest sample due; never behind next_k_, whatever the rounding of the product.
  auto k_due = static_cast<std::uint64_t>(std::floor((t_s + kDueTolerance) * params_.rate_hz));
  if (k_due < next_k_) k_due = next_k_;
  double u_dropout = 0.0;
  Eigen::Vector3d noise;
  for (; next_k_ < k_due; ++next_k_) draw_sample(u_dropout, noise);  // skipped samples
  draw_sample(u_dropout, noise);
  next_k_ = k_due + 1;
  if (u_dropout < params_.dropout) return std::nullopt;

  MocapObservation obs;
  obs.t_measured = t_s;
  obs.t_available = t_s + params_.latency;
  obs.p_W = p_true_W + params_.bias_W + noise;
  return obs;
}

}  // namespace catchsim
