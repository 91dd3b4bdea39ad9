#pragma once
/// A lab's own motion-capture recording of thrown balls: time-stamped positions, read from CSV
/// into catchsim's world frame (catchsim/throws/segmentation.hpp cuts it into throws).
///
/// The CSV: a header naming t, x, y, z (s and the recording's length unit), in any order, with
/// optional columns frame (the frame the positions are in; every row must name the expected one
/// when one is expected) and throw_id (an integer: rows with the same id are one throw). Blank
/// lines and lines starting with # are skipped. Stamps must increase (within a throw, when ids
/// are given).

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

}  // namespace catchsim
