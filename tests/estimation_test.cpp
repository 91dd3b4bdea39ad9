// Sensing and estimation: the mocap sensor's rate, latency, dropout and determinism; the ball
// estimator's filter, buffer and Eqn 2 fit, on drag-free and drag truth.

#include "catchsim/planners/estimation.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "catchsim/sim/mocap.hpp"
#include "catchsim/throws/random.hpp"
#include "catchsim/robot/types.hpp"
#include "test_support.hpp"

namespace catchsim {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kMocapRateHz = 100.0;
constexpr double kCatchTime = 1.0;  ///< s after release

/// Tennis ball: k = 0.5 rho Cd A / m with rho 1.2 kg/m^3, Cd 0.55, r 0.033 m, m 0.057 kg.
const double kTennisDrag = 0.5 * 1.2 * 0.55 * (kPi * 0.033 * 0.033) / 0.057;

struct Release {
  Eigen::Vector3d p_W, v_W;
};

/// A throw like the paper's robot experiment: from near (2.5, 2.5, 1.5) towards the robot near
/// (-1, -1), reaching catch height 0.9-1.4 m after 1 s of drag-free flight (about 6.8 m/s).
Release paper_throw(std::uint64_t seed, std::uint64_t index) {
  Rng rng(seed, index, /*stream=*/0);
  Release r;
  r.p_W = Eigen::Vector3d(2.5 + rng.uniform(-0.1, 0.1), 2.5 + rng.uniform(-0.1, 0.1),
                          1.5 + rng.uniform(-0.1, 0.1));
  const Eigen::Vector3d target_W(-1.0 + rng.uniform(-0.3, 0.3), -1.0 + rng.uniform(-0.3, 0.3),
                                 rng.uniform(0.9, 1.4));
  r.v_W = (target_W - r.p_W) / kCatchTime;
  r.v_W.z() += 0.5 * kGravity * kCatchTime;
  return r;
}

/// True ball positions at the mocap sample times k / 100 Hz, k = 0..100, under
/// dv/dt = -g z - k_drag |v| v, by RK4 at 0.1 ms (exactly ballistic for k_drag = 0 up to rounding).
std::vector<Eigen::Vector3d> flight_at_samples(const Release& r, double k_drag) {
  auto accel = [k_drag](const Eigen::Vector3d& v) -> Eigen::Vector3d {
    return Eigen::Vector3d(0.0, 0.0, -kGravity) - k_drag * v.norm() * v;
  };
  constexpr double h = 1e-4;
  constexpr int kStepsPerSample = 100;
  const int samples = static_cast<int>(std::lround(kCatchTime * kMocapRateHz));
  std::vector<Eigen::Vector3d> out{r.p_W};
  Eigen::Vector3d p = r.p_W, v = r.v_W;
  for (int k = 0; k < samples; ++k) {
    for (int s = 0; s < kStepsPerSample; ++s) testing::rk4_step(p, v, h, accel);
    out.push_back(p);
  }
  return out;
}

/// Feeds mocap samples of `truth` up to t_now (s) into a fresh estimator and returns it.
BallEstimator estimate_until(const std::vector<Eigen::Vector3d>& truth, double t_now,
                             const MocapParams& mocap, std::uint64_t seed, std::uint64_t index,
                             BallModel model = BallModel::Parabola) {
  MocapSensor sensor(mocap, seed, index);
  EstimatorParams params;
  params.model = model;
  BallEstimator est(params);
  const int last = static_cast<int>(std::lround(t_now * kMocapRateHz));
  for (int k = 0; k <= last; ++k) {
    const auto obs = sensor.observe(truth[static_cast<std::size_t>(k)], k / kMocapRateHz);
    if (obs) {
      EXPECT_EQ(est.observe(obs->t_measured, obs->p_W), ObserveStatus::Accepted);
    }
  }
  return est;
}

struct ErrorStats {
  double mean_mm = 0.0, p95_mm = 0.0;
};

ErrorStats stats_mm(std::vector<double> errors_m) {
  std::sort(errors_m.begin(), errors_m.end());
  ErrorStats s;
  for (double e : errors_m) s.mean_mm += 1e3 * e;
  s.mean_mm /= static_cast<double>(errors_m.size());
  s.p95_mm =
      1e3 * errors_m[static_cast<std::size_t>(0.95 * static_cast<double>(errors_m.size() - 1))];
  return s;
}

enum class Predictor { Fit, GravityOnly };

/// Catch-point error (true position at kCatchTime minus prediction) over n seeded throws, with the
/// estimate taken at t_estimate after release.
ErrorStats catch_point_errors(double t_estimate, double k_drag, double sigma, int n,
                              Predictor predictor = Predictor::Fit,
                              BallModel model = BallModel::Parabola) {
  MocapParams mocap;
  mocap.noise_sigma = sigma;
  std::vector<double> errors;
  for (int i = 0; i < n; ++i) {
    const auto index = static_cast<std::uint64_t>(i);
    const auto truth = flight_at_samples(paper_throw(testing::test_seed(), index), k_drag);
    const BallEstimator est =
        estimate_until(truth, t_estimate, mocap, testing::test_seed(), index, model);
    const BallParabola b = predictor == Predictor::Fit
                               ? est.fit(t_estimate)
                               : BallParabola::ballistic(est.state().p_W, est.state().v_W);
    errors.push_back((b.position(kCatchTime - t_estimate) - truth.back()).norm());
  }
  return stats_mm(errors);
}

// ---- Estimator ----

TEST(EstimatorTest, NoiseFreeFlightFitReproducesTheParabola) {
  const Eigen::Vector3d p0(2.5, 2.5, 1.5), v0(-4.9, -4.9, 4.6);
  const BallParabola truth = BallParabola::ballistic(p0, v0);
  BallEstimator est;
  for (int k = 0; k <= 40; ++k) {
    const double t = k / kMocapRateHz;
    EXPECT_EQ(est.has_fit(), k > est.params().min_states);  // the first observation is held
    ASSERT_EQ(est.observe(t, truth.position(t)), ObserveStatus::Accepted);
  }
  const double t_now = 0.4;
  const BallParabola fit = est.fit(t_now);
  EXPECT_LT((fit.position(0.5) - truth.position(t_now + 0.5)).norm(), 1e-6);
  EXPECT_LT((fit.velocity(0.5) - truth.velocity(t_now + 0.5)).norm(), 1e-6);
  EXPECT_LT((est.state().v_W - truth.velocity(t_now)).norm(), 1e-9);
}

TEST(EstimatorTest, CatchPointErrorDecreasesAsTheBallFlies) {
  // sigma = 2 mm at 100 Hz, drag-free, the default estimator; errors are 3-D distances.
  const int n = testing::scaled(200);
  std::vector<double> means;
  for (double t_estimate : {0.3, 0.5, 0.7}) {
    const ErrorStats s = catch_point_errors(t_estimate, 0.0, 0.002, n);
    std::printf(
        "  estimate at %.1f s after release: catch-point error mean %.1f mm, p95 %.1f mm (%d "
        "throws)\n",
        t_estimate, s.mean_mm, s.p95_mm, n);
    means.push_back(s.mean_mm);
  }
  EXPECT_LT(means[1], 0.8 * means[0]);
  EXPECT_LT(means[2], 0.8 * means[1]);
}

TEST(EstimatorTest, DragShortensTheRangeAndTheFitAbsorbsPartOfIt) {
  // Measured at sigma = 2 mm, 200 throws: at 0.3 s before the catch the fit misses by ~24 mm on
  // average (p95 ~35 mm), so the 1 cm at 0.3 s does NOT hold with N = 30 at 100 Hz. It is
  // the model, not the noise: noise-free, the error is still ~20 mm, because drag's jerk (about
  // 1.2 m/s^3 vertically at these speeds) makes a parabola fitted over a 0.29 s window miss by
  // ~2 cm 0.3 s ahead. What holds: the free a0 removes ~40 % of the error of a gravity-only
  // prediction, and the fit is within 1 cm on average at 0.1 s before the catch.
  EXPECT_NEAR(kTennisDrag, 0.0197, 5e-4);
  const Release r = paper_throw(testing::test_seed(), 0);
  const auto free_flight = flight_at_samples(r, 0.0), drag = flight_at_samples(r, kTennisDrag);
  const double range_free = (free_flight.back() - r.p_W).head<2>().norm();
  const double range_drag = (drag.back() - r.p_W).head<2>().norm();
  std::printf("  range after 1 s: drag-free %.3f m, drag %.3f m\n", range_free, range_drag);
  EXPECT_LT(range_drag, range_free - 0.1);

  const int n = testing::scaled(200);
  const ErrorStats fit_03 = catch_point_errors(kCatchTime - 0.3, kTennisDrag, 0.002, n);
  const ErrorStats gravity_03 =
      catch_point_errors(kCatchTime - 0.3, kTennisDrag, 0.002, n, Predictor::GravityOnly);
  const ErrorStats noise_free_03 = catch_point_errors(kCatchTime - 0.3, kTennisDrag, 0.0, n);
  const ErrorStats fit_01 = catch_point_errors(kCatchTime - 0.1, kTennisDrag, 0.002, n);
  std::printf(
      "  drag, sigma 2 mm, 0.3 s before the catch: fit mean %.1f mm p95 %.1f mm; gravity-only "
      "mean %.1f mm; noise-free fit mean %.1f mm\n",
      fit_03.mean_mm, fit_03.p95_mm, gravity_03.mean_mm, noise_free_03.mean_mm);
  std::printf("  drag, sigma 2 mm, 0.1 s before the catch: fit mean %.1f mm p95 %.1f mm\n",
              fit_01.mean_mm, fit_01.p95_mm);
  EXPECT_LT(fit_03.mean_mm, 0.75 * gravity_03.mean_mm);
  EXPECT_LT(fit_03.mean_mm, 30.0);
  EXPECT_LT(fit_01.mean_mm, 10.0);
}

TEST(EstimatorTest, DragModelPredictsTheCatchPointWithin1cm) {
  // The drag EKF learns k_drag over the whole flight, and the parabola is fitted to its predicted
  // rest of the flight, so drag's jerk is in the prediction: 0.3 s before the catch, within 1 cm.
  const int n = testing::scaled(200);
  const ErrorStats noisy = catch_point_errors(kCatchTime - 0.3, kTennisDrag, 0.002, n,
                                              Predictor::Fit, BallModel::Drag);
  const ErrorStats noise_free = catch_point_errors(kCatchTime - 0.3, kTennisDrag, 0.0, n,
                                                   Predictor::Fit, BallModel::Drag);
  const ErrorStats no_drag =
      catch_point_errors(kCatchTime - 0.3, 0.0, 0.002, n, Predictor::Fit, BallModel::Drag);
  const ErrorStats no_drag_parabola = catch_point_errors(kCatchTime - 0.3, 0.0, 0.002, n);
  std::printf(
      "  drag model, 0.3 s before the catch: drag sigma 2 mm mean %.1f mm p95 %.1f mm; drag "
      "noise-free mean %.2f mm; drag-free sigma 2 mm mean %.1f mm (parabola model %.1f mm)\n",
      noisy.mean_mm, noisy.p95_mm, noise_free.mean_mm, no_drag.mean_mm, no_drag_parabola.mean_mm);
  EXPECT_LT(noisy.mean_mm, 10.0);
  EXPECT_LT(noise_free.mean_mm, 2.0);
  // Estimating k costs nothing measurable on a drag-free flight.
  EXPECT_LT(no_drag.mean_mm, 1.2 * no_drag_parabola.mean_mm);

  MocapParams mocap;
  const auto truth = flight_at_samples(paper_throw(testing::test_seed(), 0), kTennisDrag);
  const BallEstimator est =
      estimate_until(truth, 0.7, mocap, testing::test_seed(), 0, BallModel::Drag);
  std::printf("  k_drag estimate after 0.7 s: %.4f 1/m (truth %.4f)\n", est.drag_estimate(),
              kTennisDrag);
  EXPECT_NEAR(est.drag_estimate(), kTennisDrag, 0.25 * kTennisDrag);
}

TEST(EstimatorTest, RefusesBadObservationsWithoutTouchingTheState) {
  BallEstimator est;
  EXPECT_EQ(est.observe(kNaN, Eigen::Vector3d(1, 2, 3)), ObserveStatus::NonFinite);
  EXPECT_EQ(est.observe(0.0, Eigen::Vector3d(1, 2, 3)), ObserveStatus::Accepted);
  EXPECT_EQ(est.observe(0.0, Eigen::Vector3d(1, 2, 3)), ObserveStatus::NotIncreasing);
  EXPECT_FALSE(est.has_state());
  EXPECT_EQ(est.observe(0.01, Eigen::Vector3d(1.0, 2.0, 3.0)), ObserveStatus::Accepted);
  ASSERT_TRUE(est.has_state());
  const BallState before = est.state();

  EXPECT_EQ(est.observe(0.02, Eigen::Vector3d(kNaN, 2, 3)), ObserveStatus::NonFinite);
  EXPECT_EQ(est.observe(0.02, Eigen::Vector3d(1, std::numeric_limits<double>::infinity(), 3)),
            ObserveStatus::NonFinite);
  EXPECT_EQ(est.observe(0.005, Eigen::Vector3d(1, 2, 3)), ObserveStatus::NotIncreasing);
  EXPECT_EQ(est.observe(0.01, Eigen::Vector3d(1, 2, 3)), ObserveStatus::NotIncreasing);
  EXPECT_EQ(est.state().t, before.t);
  EXPECT_EQ(est.state().p_W, before.p_W);
  EXPECT_EQ(est.state().v_W, before.v_W);
  EXPECT_EQ(est.buffered_states(), 1);
  EXPECT_STREQ(to_string(ObserveStatus::NotIncreasing),
               "observation time not after the previous one");
}

TEST(EstimatorTest, GateRefusesAGhostAndRestartsAWrongTrack) {
  const BallParabola truth = BallParabola::ballistic(Eigen::Vector3d(2.5, 2.5, 1.5), Eigen::Vector3d(-4.9, -4.9, 4.6));
  const Eigen::Vector3d ghost(0.3, 0.0, 0.0);
  EstimatorParams params;
  params.gate = 16.27;
  // A ghost in mid-flight is refused and leaves the state as it was; without the gate it is taken.
  for (const bool gated : {true, false}) {
    EstimatorParams p = params;
    p.gate = gated ? params.gate : 0.0;
    BallEstimator est(p);
    for (int k = 0; k < 20; ++k) ASSERT_EQ(est.observe(0.01 * k, truth.position(0.01 * k)), ObserveStatus::Accepted);
    const BallState before = est.state();
    const ObserveStatus status = est.observe(0.2, truth.position(0.2) + ghost);
    if (gated) {
      EXPECT_EQ(status, ObserveStatus::Outlier);
      EXPECT_EQ(est.state().p_W, before.p_W);
      EXPECT_EQ(est.state().t, before.t);
      EXPECT_EQ(est.observe(0.21, truth.position(0.21)), ObserveStatus::Accepted);
      EXPECT_LT((est.state().p_W - truth.position(0.21)).norm(), 1e-6);
    } else {
      EXPECT_EQ(status, ObserveStatus::Accepted);
      EXPECT_GT((est.state().p_W - truth.position(0.2)).norm(), 0.01);
    }
  }
  // A track started from a ghost refuses the true ball kGateRestart times, then starts again.
  BallEstimator est(params);
  ASSERT_EQ(est.observe(0.0, truth.position(0.0) + ghost), ObserveStatus::Accepted);
  int refused = 0;
  for (int k = 1; k <= 40; ++k) refused += est.observe(0.01 * k, truth.position(0.01 * k)) == ObserveStatus::Outlier;
  EXPECT_EQ(refused, EstimatorParams::kGateRestart - 1);
  ASSERT_TRUE(est.has_fit());
  EXPECT_LT((est.fit(0.4).position(0.2) - truth.position(0.6)).norm(), 1e-3);
  EXPECT_STREQ(to_string(ObserveStatus::Outlier), "beyond the gate from the prediction");
}

TEST(EstimatorTest, ReleaseDetectionKeepsTheHandOutOfTheTrack) {
  // 0.15 s of wind-up (the ball accelerated from rest at |v| / 0.15 = 45 m/s^2), then free
  // flight; 2 mm noise at 100 Hz. Seeded throws from the paper's nominal release.
  const Eigen::Vector3d p_r(2.8, 2.8, 1.5), v(-2.41, -2.41, 4.65);
  const BallParabola flight = BallParabola::ballistic(p_r, v);
  const double W = 0.15;
  EstimatorParams params;
  params.release_window = 8;
  int worst_delay = 0;
  for (int trial = 0; trial < testing::scaled(200); ++trial) {
    Rng rng(testing::test_seed(), static_cast<std::uint64_t>(trial), 0);
    BallEstimator est(params);
    int detected_at = -1;
    for (int k = -15; k < 40; ++k) {
      const double t = k * 0.01;
      const Eigen::Vector3d truth = t < 0.0 ? Eigen::Vector3d(p_r + v * t + v * (t * t / (2.0 * W))) : flight.position(t);
      const Eigen::Vector3d z = truth + 0.002 * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
      const ObserveStatus status = est.observe(t, z);
      if (status != ObserveStatus::AwaitingRelease && detected_at < 0) detected_at = k;
    }
    ASSERT_TRUE(est.released()) << "trial " << trial;
    ASSERT_TRUE(est.has_fit());
    // Hand samples far from release are never taken for free flight; the last one or two before it,
    // within a millimetre or so of the flight, may be.
    EXPECT_GE(est.buffered_state(0).t, -0.025) << "trial " << trial;
    worst_delay = std::max(worst_delay, detected_at);
  }
  std::printf("free flight detected at most %d samples after release\n", worst_delay);
  EXPECT_LE(worst_delay, 12);
}

TEST(EstimatorTest, ReleaseDetectionOnAFreeFlightTracksAsWithoutIt) {
  // From the first sample in free flight, the detected track is the track: the window is fed in.
  const BallParabola truth = BallParabola::ballistic(Eigen::Vector3d(2.5, 2.5, 1.5), Eigen::Vector3d(-4.9, -4.9, 4.6));
  EstimatorParams detecting;
  detecting.release_window = 8;
  BallEstimator with(detecting), without;
  Rng rng(testing::test_seed(), 11, 0);
  for (int k = 0; k < 40; ++k) {
    const double t = k * 0.01;
    const Eigen::Vector3d z = truth.position(t) + 0.002 * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
    const ObserveStatus a = with.observe(t, z), b = without.observe(t, z);
    EXPECT_EQ(a, k < 7 ? ObserveStatus::AwaitingRelease : ObserveStatus::Accepted) << k;
    EXPECT_EQ(b, ObserveStatus::Accepted);
  }
  ASSERT_EQ(with.buffered_states(), without.buffered_states());
  for (int i = 0; i < with.buffered_states(); ++i) {
    EXPECT_EQ(with.buffered_state(i).p_W, without.buffered_state(i).p_W) << i;
    EXPECT_EQ(with.buffered_state(i).v_W, without.buffered_state(i).v_W) << i;
  }
  EstimatorParams bad;
  bad.release_window = 2;
  EXPECT_THAT([&] { BallEstimator e(bad); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("release_window: must be 0 (a known release) or at least 4")));
}

TEST(EstimatorTest, AnObservationsReportedNoiseIsTheOneItGetsUnlessTheNoiseIsFixed) {
  // A filter told each observation's noise is the filter that assumes that noise, bit for bit,
  // for both models, with release detection and without; Fixed ignores what is reported.
  const BallParabola truth = BallParabola::ballistic(Eigen::Vector3d(2.5, 2.5, 1.5), Eigen::Vector3d(-4.9, -4.9, 4.6));
  for (const BallModel model : {BallModel::Parabola, BallModel::Drag})
    for (const int window : {0, 8}) {
      EstimatorParams assumes, reported, fixed;
      assumes.model = reported.model = fixed.model = model;
      assumes.release_window = reported.release_window = fixed.release_window = window;
      assumes.noise_sigma = fixed.noise_sigma = 0.03;
      fixed.observation_noise = ObservationNoise::Fixed;
      BallEstimator a(assumes), r(reported), f(fixed);
      Rng rng(testing::test_seed(), 12, 0);
      for (int k = 0; k < 40; ++k) {
        const double t = k * 0.01;
        const Eigen::Vector3d z = truth.position(t) + 0.03 * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
        const ObserveStatus status = a.observe(t, z);
        ASSERT_EQ(r.observe(t, z, 0.03), status) << k;
        ASSERT_EQ(f.observe(t, z, 0.002), status) << k;
      }
      ASSERT_TRUE(a.has_fit());
      for (const BallEstimator* e : {&r, &f}) {
        EXPECT_EQ(a.state().p_W, e->state().p_W);
        EXPECT_EQ(a.state().v_W, e->state().v_W);
        EXPECT_EQ(a.state().var_p, e->state().var_p);
        EXPECT_EQ(a.fit(0.4).a1, e->fit(0.4).a1);
      }
    }
  // One observation reporting a metre of noise barely moves a settled track; at its own 2 mm it
  // pulls the state a share k_p = var_p / (var_p + r) of the way.
  BallEstimator settled;
  for (int k = 0; k < 30; ++k) ASSERT_EQ(settled.observe(k * 0.01, truth.position(k * 0.01)), ObserveStatus::Accepted);
  BallEstimator trusting = settled, doubting = settled;
  const Eigen::Vector3d off = truth.position(0.30) + Eigen::Vector3d(0.1, 0, 0);
  ASSERT_EQ(trusting.observe(0.30, off), ObserveStatus::Accepted);
  ASSERT_EQ(doubting.observe(0.30, off, 1.0), ObserveStatus::Accepted);
  EXPECT_GT(trusting.state().p_W.x() - truth.position(0.30).x(), 0.01);
  EXPECT_LT(doubting.state().p_W.x() - truth.position(0.30).x(), 1e-4);
  EXPECT_EQ(settled.observe(0.31, truth.position(0.31), kNaN), ObserveStatus::NonFinite);
}

TEST(EstimatorTest, BufferKeepsTheLastNStatesAndResetForgets) {
  BallEstimator est;
  const BallParabola truth =
      BallParabola::ballistic(Eigen::Vector3d(0, 0, 2), Eigen::Vector3d(1, 0, 3));
  for (int k = 0; k < 50; ++k)
    ASSERT_EQ(est.observe(k * 0.01, truth.position(k * 0.01)), ObserveStatus::Accepted);
  ASSERT_EQ(est.buffered_states(), 30);
  EXPECT_DOUBLE_EQ(est.buffered_state(0).t, 0.20);  // states start at the second observation
  EXPECT_DOUBLE_EQ(est.buffered_state(29).t, 0.49);
  EXPECT_THROW(est.buffered_state(30), std::out_of_range);
  EXPECT_THROW(est.fit(kNaN), InputError);

  est.reset();
  EXPECT_FALSE(est.has_state());
  EXPECT_FALSE(est.has_fit());
  EXPECT_EQ(est.buffered_states(), 0);
  EXPECT_THROW(est.fit(0.0), std::logic_error);
  EXPECT_EQ(est.observe(0.0, Eigen::Vector3d(5, 5, 5)), ObserveStatus::Accepted);  // time restarts
}

TEST(EstimatorTest, BadParamsNameTheFieldAndValue) {
  auto message = [](EstimatorParams p) {
    try {
      p.validate();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EstimatorParams p;
  p.noise_sigma = -0.001;
  EXPECT_THAT(message(p), AllOf(HasSubstr("noise_sigma"), HasSubstr("-0.001")));
  p = {};
  p.accel_sigma = kNaN;
  EXPECT_THAT(message(p), AllOf(HasSubstr("accel_sigma"), HasSubstr("nan")));
  p = {};
  p.buffer_size = 2;
  EXPECT_THAT(message(p), AllOf(HasSubstr("buffer_size"), HasSubstr("2")));
  p = {};
  p.min_states = 31;
  EXPECT_THAT(message(p), AllOf(HasSubstr("min_states"), HasSubstr("31")));
  p = {};
  p.drag_prior_sigma = 0.0;
  EXPECT_THAT(message(p), AllOf(HasSubstr("drag_prior_sigma"), HasSubstr("0")));
  p = {};
  p.drag_fit_horizon = 1e9;
  EXPECT_THAT(message(p), AllOf(HasSubstr("drag_fit_horizon"), HasSubstr("1e+09")));
  EXPECT_THAT(
      [] { (void)parse_ball_model("kalman"); },
      ::testing::ThrowsMessage<InputError>(AllOf(HasSubstr("model"), HasSubstr("\"kalman\""))));
  EXPECT_EQ(parse_ball_model(to_string(BallModel::Drag)), BallModel::Drag);
  p = {};
  p.buffer_size = 0;
  EXPECT_THROW(BallEstimator{p}, InputError);
}

// ---- Mocap ----

TEST(MocapTest, SamplesAtItsRateFromA1kHzClockWithLatency) {
  MocapParams params;
  params.latency = 0.015;
  MocapSensor sensor(params, testing::test_seed(), 0);
  std::vector<double> times;
  for (int step = 0; step <= 1000; ++step) {
    const double t = step * 0.001;
    if (!sensor.sample_due(t)) continue;
    const auto obs = sensor.observe(Eigen::Vector3d(1, 2, 3), t);
    ASSERT_TRUE(obs.has_value());
    EXPECT_EQ(obs->t_measured, t);
    EXPECT_DOUBLE_EQ(obs->t_available, t + 0.015);
    times.push_back(t);
  }
  ASSERT_EQ(times.size(), 101u);
  for (std::size_t k = 0; k < times.size(); ++k)
    EXPECT_NEAR(times[k], 0.01 * static_cast<double>(k), 1e-12);
  EXPECT_NEAR(sensor.next_sample_time(), 1.01, 1e-12);
}

TEST(MocapTest, NoiseAndDropoutHaveTheirStatistics) {
  MocapParams params;
  params.dropout = 0.2;
  MocapSensor sensor(params, testing::test_seed(), 3);
  const int n = testing::scaled(20000);
  int dropped = 0, kept = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum_sq = Eigen::Vector3d::Zero();
  for (int k = 0; k < n; ++k) {
    const auto obs = sensor.observe(Eigen::Vector3d(1, 2, 3), k / params.rate_hz);
    if (!obs) {
      ++dropped;
      continue;
    }
    ++kept;
    const Eigen::Vector3d e = obs->p_W - Eigen::Vector3d(1, 2, 3);
    sum += e;
    sum_sq += e.cwiseProduct(e);
  }
  // Tolerances are about 5 standard errors.
  EXPECT_NEAR(dropped / static_cast<double>(n), 0.2, 5.0 * std::sqrt(0.2 * 0.8 / n));
  const Eigen::Vector3d mean = sum / kept;
  const Eigen::Vector3d sd = (sum_sq / kept).cwiseSqrt();
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(mean[i], 0.0, 5.0 * 0.002 / std::sqrt(kept));
    EXPECT_NEAR(sd[i], 0.002, 5.0 * 0.002 / std::sqrt(2.0 * kept));
  }
}

TEST(MocapTest, BurstsKeepTheShareLostAndHaveTheirMeanLength) {
  MocapParams params;
  params.dropout = 0.3;
  params.dropout_burst = 8.0;
  MocapSensor sensor(params, testing::test_seed(), 5);
  const int n = testing::scaled(50000);
  int dropped = 0, runs = 0;
  bool was_lost = false;
  for (int k = 0; k < n; ++k) {
    const bool lost = !sensor.observe(Eigen::Vector3d(1, 2, 3), k / params.rate_hz);
    dropped += lost;
    runs += lost && !was_lost;
    was_lost = lost;
  }
  // Runs make the share vary more than independent losses: about 5 standard errors of n / 16
  // effective samples, and 15 % on the mean run length (its spread is about its mean).
  EXPECT_NEAR(dropped / static_cast<double>(n), 0.3, 5.0 * std::sqrt(0.3 * 0.7 * 16.0 / n));
  EXPECT_NEAR(dropped / static_cast<double>(runs), 8.0, 1.2);
}

TEST(MocapTest, GhostMarkersLieAtTheirDistance) {
  MocapParams params;
  params.noise_sigma = 0.0;
  params.outlier_rate = 0.1;
  params.outlier_distance = 0.3;
  MocapSensor sensor(params, testing::test_seed(), 6);
  const int n = testing::scaled(20000);
  int ghosts = 0;
  const Eigen::Vector3d p(1, 2, 3);
  for (int k = 0; k < n; ++k) {
    const auto obs = sensor.observe(p, k / params.rate_hz);
    ASSERT_TRUE(obs);
    const double d = (obs->p_W - p).norm();
    if (d == 0.0) continue;
    ++ghosts;
    ASSERT_NEAR(d, 0.3, 1e-12);
  }
  EXPECT_NEAR(ghosts / static_cast<double>(n), 0.1, 5.0 * std::sqrt(0.1 * 0.9 / n));
}

TEST(MocapTest, StampErrorsHaveTheirSpreadKeepOrderAndLeaveTheOtherDrawsAlone) {
  MocapParams params;
  params.timestamp_jitter = 0.0008;  // 0.08 of the 10 ms period
  MocapParams plain = params;
  plain.timestamp_jitter = 0.0;
  MocapSensor sensor(params, testing::test_seed(), 9), reference(plain, testing::test_seed(), 9);
  const int n = testing::scaled(20000);
  double sum = 0.0, sum2 = 0.0, last = -1.0;
  for (int k = 0; k < n; ++k) {
    const double t = k / params.rate_hz;
    const auto obs = sensor.observe(Eigen::Vector3d(1, 2, 3), t);
    const auto ref = reference.observe(Eigen::Vector3d(1, 2, 3), t);
    ASSERT_TRUE(obs && ref);
    EXPECT_EQ(obs->p_W, ref->p_W) << "the position holds at the true time, with the same noise";
    EXPECT_EQ(obs->t_available, ref->t_available);
    ASSERT_GT(obs->t_measured, last);
    last = obs->t_measured;
    const double e = obs->t_measured - t;
    ASSERT_LE(std::abs(e), 0.45 / params.rate_hz);
    sum += e;
    sum2 += e * e;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 5.0 * 0.0008 / std::sqrt(n));
  EXPECT_NEAR(sd, 0.0008, 0.05 * 0.0008);
}

TEST(MocapTest, OcclusionHidesTheBallAtReleaseAndNearTheCup) {
  MocapParams params;
  params.occlusion_after_release = 0.05;
  params.occlusion_near_cup = 0.3;
  MocapSensor sensor(params, testing::test_seed(), 10);
  int seen = 0;
  for (int k = 0; k < 100; ++k) {
    const double t = k / params.rate_hz;
    const double cup_distance = 1.0 - t;  // the ball closing in on the cup at 1 m/s
    const bool visible = t >= 0.05 - 1e-12 && cup_distance >= 0.3;
    const auto obs = sensor.observe(Eigen::Vector3d::Zero(), t, cup_distance);
    ASSERT_EQ(obs.has_value(), visible) << "t = " << t;
    seen += visible;
  }
  EXPECT_EQ(seen, 66);  // 0.05 s to 0.70 s
}

TEST(MocapTest, DrawsDependOnlyOnSeedIndexAndSample) {
  MocapParams params;
  params.dropout = 0.3;
  params.dropout_burst = 4.0;
  params.outlier_rate = 0.2;
  auto run = [&](std::uint64_t index, int step_ms) {
    MocapSensor sensor(params, testing::test_seed(), index);
    std::vector<std::optional<MocapObservation>> out(101);
    for (int ms = 0; ms <= 1000; ms += step_ms) {
      const double t = ms * 0.001;
      if (sensor.sample_due(t))
        out[static_cast<std::size_t>(ms / 10)] = sensor.observe(Eigen::Vector3d::Zero(), t);
    }
    return out;
  };
  const auto a = run(7, 1), b = run(7, 1), c = run(8, 1), coarse = run(7, 20);
  int both_kept = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].has_value(), b[k].has_value());
    if (a[k]) {
      EXPECT_EQ(a[k]->p_W, b[k]->p_W);
    }
    if (a[k] && c[k]) {
      ++both_kept;
      EXPECT_NE(a[k]->p_W, c[k]->p_W);  // another trial index, other noise
    }
    // Polling every 20 ms skips the odd samples, yet the even ones get the same draws.
    if (k % 2 == 0) {
      ASSERT_EQ(a[k].has_value(), coarse[k].has_value());
      if (a[k]) {
        EXPECT_EQ(a[k]->p_W, coarse[k]->p_W);
      }
    }
  }
  EXPECT_GT(both_kept, 30);
}

TEST(MocapTest, RefusesBadParamsAndBadCalls) {
  auto message = [](MocapParams p) {
    try {
      MocapSensor sensor(p, 1, 0);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  MocapParams p;
  p.rate_hz = -1;
  EXPECT_EQ(message(p), "mocap: rate_hz: must be in (0, 10000], got -1");
  p = {};
  p.noise_sigma = kNaN;
  EXPECT_THAT(message(p), AllOf(HasSubstr("noise_sigma"), HasSubstr("nan")));
  p = {};
  p.latency = -0.5;
  EXPECT_THAT(message(p), AllOf(HasSubstr("latency"), HasSubstr("-0.5")));
  p = {};
  p.dropout = 1.5;
  EXPECT_THAT(message(p), AllOf(HasSubstr("dropout"), HasSubstr("1.5")));
  p = {};
  p.bias_W.y() = kNaN;
  EXPECT_THAT(message(p), AllOf(HasSubstr("bias[1]"), HasSubstr("nan")));
  p = {};
  p.timestamp_jitter = 0.002;  // a fifth of the 10 ms period: stamps would swap
  EXPECT_THAT(message(p), AllOf(HasSubstr("mocap.timestamp_jitter: must be at most a tenth"), HasSubstr("0.002")));

  MocapSensor sensor(MocapParams{}, 1, 0);
  EXPECT_THROW(sensor.observe(Eigen::Vector3d(kNaN, 0, 0), 0.0), InputError);
  EXPECT_TRUE(sensor.observe(Eigen::Vector3d::Zero(), 0.0).has_value());
  EXPECT_FALSE(sensor.sample_due(0.005));
  EXPECT_THAT([&] { (void)sensor.observe(Eigen::Vector3d::Zero(), 0.005); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("no sample due at t = 0.005")));
  EXPECT_THROW(sensor.observe(Eigen::Vector3d::Zero(), kNaN), InputError);
  EXPECT_THAT([&] { (void)sensor.observe(Eigen::Vector3d::Zero(), 0.01, kNaN); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("cup distance")));
}

}  // namespace
}  // namespace catchsim
