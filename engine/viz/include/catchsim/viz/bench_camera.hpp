#pragma once
/// `catchsim bench-camera`: what one camera frame costs (render and read-back, noise, detection)
/// at two sizes on this machine's renderer, and how well the detector finds the ball in them,
/// against the truth and beside the noise model's prediction.

#include "catchsim/sim/camera.hpp"
#include "catchsim/sim/trial.hpp"
#include "catchsim/throws/throws.hpp"

#include <iosfwd>
#include <string>
#include <vector>

namespace catchsim {

struct CameraBenchSize {
  int width = 0, height = 0;
  double render_ms = 0, noise_ms = 0, detect_ms = 0;  ///< medians per frame
  int frames = 0;
};

/// The detector's errors over frames whose ball lies in one band of distance from the camera.
struct CameraAccuracyBin {
  double z_lo = 0, z_hi = 0;  ///< m along the optical axis
  int frames = 0, detected = 0;
  double bias = 0, rms = 0;   ///< of the detected centre along the axis and in all, m
  double rms_along = 0;       ///< of the detected centre along the axis, m
  double reported = 0;        ///< the RMS of the noise std the detections report (BallDetection::sigma), m
  /// The blob's centroid against the true centre's projection, pixels: the length of the mean
  /// offset and the RMS offset; what a triangulating pair's rays inherit.
  double pixel_bias = 0, pixel_rms = 0;
  double model_rms = 0;       ///< the noise model's depth RMS at the band's middle, m (one pixel's)
  /// What the model predicts for the detector's depth there: the median of the n pixels the ball
  /// covers, 1.2533 model_rms / sqrt(n), n = pi (fx r / z)^2.
  double model_detector_rms = 0;
};

struct CameraBenchReport {
  std::string renderer, camera;
  std::vector<CameraBenchSize> sizes;
  std::vector<CameraAccuracyBin> accuracy;  ///< at the camera's own size, noise on
};

/// The first throw of the distribution flown once; `frames` moments of its flight rendered by the
/// camera (its preset pose) at 424x240 and at 848x480 (its intrinsics scaled), each with noise and
/// detection timed; the detections at the camera's own size against the ball's true position.
CameraBenchReport run_bench_camera(const RobotModel& model, const RobotDescription& description,
                                   const ThrowDistribution& distribution, const TrialConfig& config,
                                   const CameraParams& camera, int frames);
void print_bench_camera(const CameraBenchReport& r, std::ostream& out);

/// The camera at another image size: the same field of view (intrinsics scaled).
CameraParams scaled_camera(const CameraParams& camera, int width, int height);

}  // namespace catchsim
