#pragma once
/// A lab's own motion-capture recording of thrown balls: time-stamped positions, read from CSV
/// into catchsim's world frame, and cut into throws where the ball flies free.
///
/// The CSV: a header naming t, x, y, z (s and the recording's length unit), in any order, with
/// optional columns frame (the frame the positions are in; every row must name the expected one
/// when one is expected) and throw_id (an integer: rows with the same id are one throw). Blank
/// lines and lines starting with # are skipped. Stamps must increase (within a throw, when ids
/// are given).

#include "catchsim/throws/throw.hpp"

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace catchsim {

/// From the recording's frame to catchsim's world: units, axes, then a placement (a lab's
/// motion-capture origin is not the robot's): p_W = R_z(yaw) * (unit * axes(p)) + offset.
struct RecordingFrame {
  double unit = 1.0;   ///< metres per recorded length unit (0.001 for millimetres)
  bool y_up = false;   ///< the recording's y axis points up (many mocap exports): (x, y, z) -> (x, -z, y)
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< m, in the world
  double yaw_deg = 0.0;                              ///< about the world's z
  std::string frame;   ///< the frame column's expected value; empty: any, or none
  double max_gap = 0.5;  ///< s: a longer gap inside one throw_id is an error

  Eigen::Vector3d to_world(const Eigen::Vector3d& p) const;
};

/// Parses "x,y,z,yaw_deg" (m, m, m, degrees), or the first line of the file `text` names that is
/// not blank or a # comment, into the placement of `frame`; InputError naming `flag` otherwise.
RecordingFrame with_placement(RecordingFrame frame, const std::string& text, const std::string& flag);

struct RecordedSample {
  double t = 0.0;                                 ///< s, the recording's stamp
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  ///< m, in the world
  std::int64_t throw_id = -1;                     ///< -1: the file has no throw_id column
  int line = 0;                                   ///< of the file, for messages
};

struct Recording {
  std::string source;
  bool has_throw_ids = false;
  std::vector<RecordedSample> samples;  ///< in file order
};

/// Reads a CSV recording; InputError listing the bad lines ("F:12: column z: 'abc' is not a
/// finite number", "F:40: t = 0.5 s does not follow 0.51 s", a gap, a frame, a missing column).
Recording read_recording_csv(const std::string& path, const RecordingFrame& frame);

/// Writes samples as a CSV recording (t,x,y,z, and throw_id with `throw_ids`; every digit kept)
/// that read_recording_csv reads back exactly; InputError naming the file on a failed write.
void write_recording_csv(const std::string& path, const std::vector<RecordedSample>& samples, bool throw_ids = true);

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
