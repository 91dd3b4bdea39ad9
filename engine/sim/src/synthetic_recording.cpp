#include "catchsim/sim/synthetic_recording.hpp"

#include "catchsim/planners/ball.hpp"

#include <cmath>

namespace catchsim {
namespace {

/// The ball's acceleration in free flight, as the world applies it.
Eigen::Vector3d acceleration(const BallParams& b, const Eigen::Vector3d& v) {
  Eigen::Vector3d a(0.0, 0.0, -kGravity);
  if (b.drag) a -= b.drag_per_speed_sq() * v.norm() * v;
  if (b.magnus) a += b.lift_slope * 0.5 * b.air_density * kPi * b.radius * b.radius * b.radius / b.mass * b.spin.cross(v);
  return a;
}

}  // namespace

std::vector<RecordedSample> synthetic_recording(const Throw& t, const TrialConfig& config, double t_offset,
                                                std::int64_t throw_id) {
  config.validate();
  if (!t.p.allFinite() || !t.v.allFinite()) throw InputError("synthetic recording: the throw must be finite");
  MocapSensor mocap(config.mocap, config.seed, config.index);
  const BallParams& ball = config.world.ball;
  const bool free_fall = !ball.drag && !(ball.magnus && ball.spin.squaredNorm() > 0.0);
  // RK4 at the control step where the flight is not a parabola; exact where it is.
  const double h = config.world.dt;
  Eigen::Vector3d p = t.p, v = t.v;
  double t_now = 0.0;
  std::vector<RecordedSample> out;
  for (;;) {
    const double t_k = mocap.next_sample_time();
    if (t_k > config.max_time) break;
    if (free_fall) {
      p = t.p + t.v * t_k + Eigen::Vector3d(0.0, 0.0, -0.5 * kGravity * t_k * t_k);
    } else {
      while (t_now + h <= t_k + 1e-12) {
        const Eigen::Vector3d k1v = acceleration(ball, v), k1p = v;
        const Eigen::Vector3d k2v = acceleration(ball, v + 0.5 * h * k1v), k2p = v + 0.5 * h * k1v;
        const Eigen::Vector3d k3v = acceleration(ball, v + 0.5 * h * k2v), k3p = v + 0.5 * h * k2v;
        const Eigen::Vector3d k4v = acceleration(ball, v + h * k3v), k4p = v + h * k3v;
        p += h / 6.0 * (k1p + 2.0 * k2p + 2.0 * k3p + k4p);
        v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        t_now += h;
      }
    }
    if (p.z() <= ball.radius) break;
    if (const auto obs = mocap.observe(p, t_k))
      out.push_back({t_offset + obs->t_measured, obs->p_W, throw_id, 0});
  }
  return out;
}

}  // namespace catchsim
