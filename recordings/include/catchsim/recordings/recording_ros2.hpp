#pragma once
/// Recordings in ROS 2 bags (MCAP, as `ros2 bag record` writes them, CDR messages), read into
/// catchsim's world and written back out.
///
/// A bag's topic holds the ball's position as geometry_msgs/msg/PointStamped (point),
/// PoseStamped (pose.position) or TransformStamped / tf2_msgs/msg/TFMessage (the transform whose
/// child_frame_id is the ball's; the other transforms are ignored). Each sample's time is its
/// header stamp, sec + nanosec * 1e-9 s, kept as given (nothing is subtracted): a double resolves a
/// stamp counted from boot or from 0 to the nanosecond, an epoch stamp (1.7e9 s) to about 0.2 us.
/// With `log_time` the MCAP log time (when the recorder received it) is used instead. The messages
/// are taken in log-time order and their stamps must increase. A bag has no throw ids, so, as in a
/// CSV without them, a gap is not an error: the ball out of view between throws is what a long
/// bag holds, and no free-flight window spans a gap (SegmentParams::max_gap). Positions are in the
/// recording's frame and units and go through RecordingFrame::to_world like the CSV's; a header's
/// frame_id (a TF's parent frame) must be RecordingFrame::frame when that is set.

#include "catchsim/recordings/recording.hpp"

#include <string>
#include <vector>

namespace catchsim {

struct Ros2Options {
  std::string topic;        ///< required for a bag
  std::string child_frame;  ///< the ball's child_frame_id: required for TF topics, refused for others
  bool log_time = false;    ///< time the samples by the MCAP log time instead of the header stamp
};

/// Reads one topic of a ROS 2 bag (MCAP). Samples' `line` is the message's number on the topic
/// (from 1); InputError "PATH: message 12 (log time 1.23 s): ..." for the bad messages (the first
/// 20 listed), or naming the topics, types, child frames the bag does have.
Recording read_recording_ros2(const std::string& path, const RecordingFrame& frame, const Ros2Options& options);

/// A bag (MCAP magic, or the extension .mcap) or else a CSV recording. The ROS 2 options must be
/// empty for a CSV (InputError naming the flag).
Recording read_recording(const std::string& path, const RecordingFrame& frame, const Ros2Options& options);

struct Ros2WriteOptions {
  std::string topic = "/ball";
  /// geometry_msgs/msg/PointStamped, PoseStamped, TransformStamped or tf2_msgs/msg/TFMessage
  std::string type = "geometry_msgs/msg/PointStamped";
  std::string frame_id = "world";   ///< every header's frame_id (a TF's parent frame)
  std::string child_frame = "ball";  ///< the TF types' child_frame_id
  double t_offset = 0.0;             ///< s, added to each sample's t for its stamp
};

/// Writes samples (world frame, t in s) as `ros2 bag record` would: profile "ros2", the schema as
/// its ros2msg definition, CDR messages with log and publish time the stamp in ns (rounded).
/// Stamps must increase and fit builtin_interfaces/Time (0 to 2^31 s); InputError otherwise.
void write_recording_ros2(const std::string& path, const std::vector<RecordedSample>& samples,
                          const Ros2WriteOptions& options);

}  // namespace catchsim
