#pragma once
/// A recording cut into throws where the ball flies free: each throw's samples and the release
/// state fitted to them, and the stretches that looked like throws and were not kept.

#include "catchsim/recordings/recording.hpp"
#include "catchsim/throws/throw.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace catchsim {

struct SegmentParams {
  double noise_sigma = 0.002;  ///< of the recording's positions, m: the free-flight test's scale
  double gravity = 9.81;
  /// s: each free-flight test spans this long (at least 4 samples). Shorter cannot tell a ball at
  /// rest from one falling: over 70 ms at 2 mm noise, gravity bends a path by about the noise.
  double window = 0.15;
  double min_speed = 1.0;      ///< m/s: a slower fit is a ball in the hand, not thrown
  double min_duration = 0.2;   ///< s: shorter free flights are skipped
  double max_gap = 0.1;        ///< s: a window does not span a longer gap (the ball out of view)
  double floor_z = 0.0;        ///< m: a ball at or below it has landed
  /// m/s^2: how far air drag may pull a flight from gravity's parabola where runs are joined (the
  /// two sides' fits must meet). A tennis ball's drag (C_D 0.507, Cross and Lindsey 2014) is
  /// 1.8 m/s^2 at 10 m/s.
  double max_drag = 3.0;
};

/// One throw cut from a recording: samples [first, last] of the recording, and the free flight
/// fitted to all of them (the release state at the first sample's time).
struct RecordedThrow {
  std::int64_t id = 0;  ///< the throw_id, or the throw's number in the file from 0
  std::size_t first = 0, last = 0;
  double t0 = 0.0, t1 = 0.0;
  Throw release;
  double rms_residual = 0.0;  ///< of the fit, m
};

/// A stretch of the recording that looked like a throw but was not kept, and why.
struct SkippedStretch {
  double t0 = 0.0, t1 = 0.0;
  std::int64_t id = -1;
  std::string why;
};

struct Segmentation {
  std::vector<RecordedThrow> throws;
  std::vector<SkippedStretch> skipped;
};

/// Free flight is where every window of `window` seconds of samples (no gap beyond max_gap, all
/// above the floor) fits a flight under gravity alone (chi-square at 99.9 %) at min_speed or more
/// (over 0.15 s a tennis ball's drag bends it by a quarter of a millimetre); a throw is a run of
/// such windows lasting min_duration or more. Throws do not cross throw_ids. The release state is
/// fitted under gravity alone to the longest stretch from the first sample that it explains.
Segmentation segment_throws(const Recording& recording, const SegmentParams& params);

}  // namespace catchsim
