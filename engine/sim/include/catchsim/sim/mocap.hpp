#pragma once
/// A motion-capture sensor for the ball (the paper's Vicon): position samples at a fixed rate with
/// Gaussian noise, a fixed latency, dropouts (independent or in bursts) and ghost markers, all
/// drawn from seeded Rngs.

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <optional>

#include "catchsim/throws/random.hpp"
#include "catchsim/core/fields.hpp"

namespace catchsim {

struct MocapParams {
  double rate_hz = 100;        ///< sample rate; sample k is taken at t_k = k / rate_hz, s
  double noise_sigma = 0.002;  ///< std of the position noise per axis, m
  double latency = 0.0;        ///< delay from measurement to availability, s
  double dropout = 0.0;        ///< probability that a sample is lost, in [0, 1]
  /// Mean length of a run of lost samples (occlusion comes in bursts); 0: each sample is lost
  /// independently. The long-run share lost stays `dropout`.
  double dropout_burst = 0.0;
  /// Probability that a sample is a ghost marker: a point outlier_distance from the ball in a
  /// random direction, instead of the ball.
  double outlier_rate = 0.0;
  double outlier_distance = 0.3;  ///< m
  /// Std of the error of each sample's time stamp, s (the position holds at the true sample time,
  /// the estimator is told another); each error is bounded to 0.45 of a sample period so that stamps
  /// keep their order. At most a tenth of the period.
  double timestamp_jitter = 0.0;
  /// Samples taken before this time after release are lost: the thrower's hand hides the ball, s.
  double occlusion_after_release = 0.0;
  /// Samples with the ball within this distance of the cup link's origin are lost: the cup and the
  /// hand hide it at the end, m.
  double occlusion_near_cup = 0.0;
  /// Fixed error of the mocap-to-world calibration added to every sample, m.
  Eigen::Vector3d bias_W = Eigen::Vector3d::Zero();

  void fields(fields::Archive& a);
  /// Throws InputError naming the field and value: rate_hz <= 0, noise_sigma or latency < 0,
  /// dropout outside [0, 1], a bias component beyond 1 m, or anything non-finite.
  void validate() const;
};

/// One mocap sample of the ball centre.
struct MocapObservation {
  double t_measured = 0.0;   ///< time the position holds at, s
  double t_available = 0.0;  ///< t_measured + latency: the earliest time a consumer may use it, s
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  ///< measured position in the world, m
  double sigma = 0.0;  ///< the noise std per axis it reports, m; 0: none (the motion capture's)
};

/// Usage from a fixed-step simulator: each step, `if (sensor.sample_due(t)) obs = sensor.observe(
/// ball_W, t);`, then deliver `*obs` to the estimator once the clock reaches obs->t_available.
///
/// Sample k always consumes the same draws from Rng(seed, trial_index, 1) (noise, dropout),
/// Rng(seed, trial_index, 3) (ghosts) and Rng(seed, trial_index, 4) (stamp errors), dropped or
/// not, and
/// samples the caller skipped are burnt: sample k's noise and dropout depend only on
/// (seed, trial_index, k), never on how often the caller polls.
class MocapSensor {
 public:
  /// Validates params (InputError); the first sample is due at t = 0.
  MocapSensor(const MocapParams& params, std::uint64_t seed, std::uint64_t trial_index);

  /// True when the next sample time is <= t_s (to within 1 ns, so that k / rate_hz computed by
  /// the caller's clock counts as reached).
  bool sample_due(double t_s) const;

  /// Time of the next sample not yet taken, s.
  double next_sample_time() const;

  /// Takes the latest sample due at t_s (skipping earlier ones) with the ball at p_true_W at t_s;
  /// std::nullopt when that sample is dropped. The observation's t_measured is t_s itself, which
  /// equals t_k when the caller's step divides the sample period. Throws InputError when no sample
  /// is due (including time going backwards) or when an input is non-finite. `cup_distance` is the
  /// ball's distance from the cup, for occlusion_near_cup.
  std::optional<MocapObservation> observe(const Eigen::Vector3d& p_true_W, double t_s,
                                          double cup_distance = std::numeric_limits<double>::infinity());

  /// A recorded sample stamped t_s (after the last one), with this sensor's errors added as to any
  /// sample: it consumes the next sample's draws. std::nullopt when that sample is lost.
  /// InputError for a non-finite input or a stamp not after the last.
  std::optional<MocapObservation> observe_recorded(const Eigen::Vector3d& p_W, double t_s,
                                                   double cup_distance = std::numeric_limits<double>::infinity());

  /// A sample of the ball in the thrower's hand at time t_s < 0 (before release): noise and bias
  /// as any sample, drawn from Rng(seed, trial_index, 5) in the order of the calls, so the samples
  /// after release keep their draws. InputError for a non-finite input or t_s >= 0.
  MocapObservation observe_hand(const Eigen::Vector3d& p_true_W, double t_s);

  const MocapParams& params() const { return params_; }

 private:
  static constexpr double kDueTolerance = 1e-9;  ///< s

  /// Sample next_k_ with the ball at p_W, stamped t_s: its draws, then what the sensor reports.
  std::optional<MocapObservation> take(const Eigen::Vector3d& p_W, double t_s, double cup_distance);
  void draw_sample(double& u_dropout, Eigen::Vector3d& noise);
  void draw_ghost(double& u_ghost, Eigen::Vector3d& direction);
  /// Whether sample k is lost, given its draw: independent, or a two-state burst chain.
  bool lost(double u_dropout);

  MocapParams params_;
  Rng rng_;
  Rng ghost_rng_;        ///< ghosts draw from their own stream: the noise and dropouts keep theirs
  Rng stamp_rng_;        ///< and so do the stamp errors
  Rng hand_rng_;         ///< and the samples before release
  bool in_burst_ = false;
  std::uint64_t next_k_ = 0;  ///< index of the next sample not yet taken
  double last_recorded_ = -std::numeric_limits<double>::infinity();  ///< stamp of the last recorded sample
};

}  // namespace catchsim
