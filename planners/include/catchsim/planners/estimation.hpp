#pragma once
/// Ball estimation (paper Sec. V-A): a Kalman filter of the ball's position and velocity under
/// gravity, a buffer of the last N filtered states, and the least-squares parabola of Eqn 2 fitted
/// to that buffer for the planners. A second model, beyond the paper, estimates quadratic air drag
/// as well and hands the planners the parabola closest to the predicted rest of the flight.

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "catchsim/planners/ball.hpp"
#include "catchsim/core/fields.hpp"

namespace catchsim {

/// Which ball model the estimator fits.
enum class BallModel {
  /// The paper's: a gravity-only filter and Eqn 2 fitted to the last buffer_size states, whose
  /// free a0 absorbs drag only as a constant acceleration over the buffer.
  Parabola,
  /// An extended Kalman filter of [p, v, k_drag] under dv/dt = g - k_drag |v| v; the parabola for
  /// the planners is fitted to the filter's prediction of the flight from now on.
  Drag,
};

const char* to_string(BallModel model);

/// What noise the filter gives an observation.
enum class ObservationNoise {
  /// noise_sigma for every observation.
  Fixed,
  /// The observation's own when it reports one (a camera's detection, from its depth's spread),
  /// noise_sigma when it does not (the motion capture's).
  Reported,
};
/// "parabola" or "drag"; InputError naming the value otherwise.
BallModel parse_ball_model(const std::string& name);

struct EstimatorParams {
  BallModel model = BallModel::Parabola;
  double noise_sigma = 0.002;  ///< measurement noise std per axis, m
  ObservationNoise observation_noise = ObservationNoise::Reported;
  /// Std of the unmodelled acceleration (drag, spin) per axis, m/s^2, as piecewise-constant white
  /// noise per filter step. About a tennis ball's drag at 6 m/s (0.7 m/s^2): a stiffer filter
  /// wins without drag and loses with it (mean catch-point error 0.3 s ahead, sigma 2 mm, the
  /// paper's throw: 0.1 gives 3 mm drag-free but 53 mm with drag; 1.0 gives 11 mm and 24 mm).
  double accel_sigma = 1.0;
  int buffer_size = 30;       ///< filtered states kept for the fit (the paper's N)
  int min_states = 10;        ///< filtered states needed before has_fit()
  double gravity = kGravity;  ///< along -z of the world, m/s^2
  /// Std of the fit's prior on the parabola's acceleration 2 a0 around (0, 0, -gravity), m/s^2:
  /// weak next to drag's pull on a full buffer, it only keeps a short buffer well posed.
  double fit_accel_prior_sigma = 2.0;
  /// Outlier gate: an observation whose squared Mahalanobis distance from the prediction exceeds
  /// this is refused (ObserveStatus::Outlier), so a ghost marker is not swallowed. 0: no gate.
  /// 16.27 is the chi-square 99.9 % point for 3 degrees of freedom. kGateRestart refusals in a
  /// row mean the track itself is wrong (a ghost among the two it started from): the filter
  /// starts again from the latest observation.
  double gate = 0.0;
  static constexpr int kGateRestart = 3;
  /// Release detection: the track starts only once this many observations in a row fit free
  /// flight (gravity alone, a chi-square test at 99.9 % on noise_sigma), and starts from them; the
  /// samples of the ball in the thrower's hand before never enter it. 0: the track starts at the
  /// first observation (the paper's known release). At least 4 otherwise.
  int release_window = 0;

  // BallModel::Drag only.
  /// Prior on k_drag = rho Cd A / (2 m), 1/m: mean and std. The default std spans no drag to
  /// twice a tennis ball's 0.02.
  double drag_prior_mean = 0.0;
  double drag_prior_sigma = 0.04;
  /// Unmodelled acceleration left once drag is modelled (spin, wind), m/s^2.
  double drag_accel_sigma = 0.1;
  /// The predicted flight the parabola is fitted to ends at this height (m, the floor) or after
  /// drag_fit_horizon seconds, whichever comes first.
  double drag_fit_floor_z = 0.0;
  double drag_fit_horizon = 1.5;

  void fields(fields::Archive& a);
  /// Throws InputError naming the field and value.
  void validate() const;
};

/// A time-stamped position, s and m.
using TimedPoint = std::pair<double, Eigen::Vector3d>;

/// The best free flight under gravity alone (along -z) through n points: p(t) = p0 + v0 (t - t_0)
/// - g (t - t_0)^2 / 2 with t_0 the first point's time, by least squares; returns the residual in
/// units of sigma^2, chi-square with 3 (n - 2) degrees of freedom when the points are a free
/// flight with noise sigma. n >= 3 and increasing times.
double free_flight_chi2(const TimedPoint* points, int n, double gravity, double sigma, Eigen::Vector3d* p0 = nullptr,
                        Eigen::Vector3d* v0 = nullptr);
/// Whether a chi2 of free_flight_chi2 over n points lies within its 99.9 % point.
bool free_flight_accepts(double chi2, int n);

/// Why observe() refused an observation; the estimator's state is untouched when it does.
enum class ObserveStatus {
  Accepted,
  NonFinite,      ///< a NaN or infinite time or coordinate
  NotIncreasing,  ///< t is not after the previous accepted observation
  Outlier,        ///< beyond the gate (EstimatorParams::gate) from the filter's prediction
  AwaitingRelease,  ///< held: the last release_window observations do not yet fit free flight
};

const char* to_string(ObserveStatus status);

/// One filtered ball state in the world frame.
struct BallState {
  double t = 0.0;                                 ///< s
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  ///< m
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  ///< m/s
  double var_p = 0.0;                             ///< position variance per axis, m^2
  double var_v = 0.0;                             ///< velocity variance per axis, m^2/s^2
};

/// Kalman filter + state buffer + Eqn 2 fit. With BallModel::Parabola the three axes are
/// independent 2-state filters [p, v] that differ only in their input (gravity on z), so they share
/// one covariance; with BallModel::Drag one 7-state EKF couples them through drag.
/// The first observation is held; the second initialises the filter by two-point differencing,
/// so a noise-free ballistic flight is tracked exactly. No allocation after construction.
class BallEstimator {
 public:
  /// Validates params (InputError) and sizes the buffer once.
  explicit BallEstimator(const EstimatorParams& params = {});

  /// Adds a measured position z_W (m) taken at time t (s), with the noise std per axis it reports
  /// (m; 0: none, noise_sigma); refuses bad input without changing any state.
  [[nodiscard]] ObserveStatus observe(double t, const Eigen::Vector3d& z_W, double sigma = 0.0);

  /// Forgets everything (a new throw).
  void reset();

  /// True once min_states filtered states are buffered.
  bool has_fit() const { return count_ >= params_.min_states; }

  /// True once free flight has been detected (always, without release detection).
  bool released() const { return params_.release_window == 0 || released_; }

  /// True once the filter is initialised (two observations).
  bool has_state() const { return count_ > 0; }

  /// The latest filtered state; std::logic_error before has_state().
  const BallState& state() const;

  /// Number of buffered states (at most buffer_size).
  int buffered_states() const { return count_; }

  /// Buffered state i, 0 = oldest; std::out_of_range outside [0, buffered_states()).
  const BallState& buffered_state(int i) const;

  /// The drag model's current estimate of k_drag (1/m); 0 for BallModel::Parabola.
  double drag_estimate() const;

  /// Eqn 2 fitted to the buffered states (Parabola) or to the predicted flight (Drag), with t = 0
  /// at t_now (s; may be past the last state, e.g.
  /// by the sensor latency). std::logic_error before has_fit(); InputError for a non-finite t_now.
  BallParabola fit(double t_now) const;

  const EstimatorParams& params() const { return params_; }

 private:
  EstimatorParams params_;
  std::vector<BallState> ring_;  ///< fixed size buffer_size
  int head_ = 0;                 ///< slot of the next state
  int count_ = 0;                ///< buffered states, saturating at buffer_size
  bool have_first_ = false;      ///< a held first observation awaiting the second
  double t_first_ = 0.0;
  double r_first_ = 0.0;  ///< the held first observation's noise variance
  double r_ = 0.0;        ///< the noise variance of the observation being filtered, m^2
  Eigen::Vector3d p_first_W_ = Eigen::Vector3d::Zero();
  BallState x_;       ///< current filtered state
  int refused_ = 0;   ///< gate refusals in a row
  bool released_ = false;
  std::vector<TimedPoint> window_;  ///< release_window slots, oldest first
  std::vector<double> window_sigma_;  ///< their noise std
  int window_count_ = 0;
  double p01_ = 0.0;  ///< position-velocity covariance (var_p, var_v live in x_)
  Eigen::Matrix<double, 7, 1> xd_ = Eigen::Matrix<double, 7, 1>::Zero();  ///< Drag: [p, v, k]
  Eigen::Matrix<double, 7, 7> pd_ = Eigen::Matrix<double, 7, 7>::Zero();  ///< Drag: covariance

  void push(const BallState& s);
  /// observe() once the ball is in free flight.
  ObserveStatus track(double t, const Eigen::Vector3d& z_W, double sigma);
  /// The noise std the filter gives an observation reporting `sigma`.
  double noise_of(double sigma) const;
  void start_drag(double dt);
  /// The filter's update with z_W; false, with nothing changed, when the gate refuses it.
  bool update_drag(double t, const Eigen::Vector3d& z_W);
  bool update_parabola(double t, const Eigen::Vector3d& z_W);
  BallParabola fit_parabola(double t_now) const;
  BallParabola fit_drag(double t_now) const;
};

}  // namespace catchsim
