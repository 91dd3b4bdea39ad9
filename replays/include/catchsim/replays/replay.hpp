#pragma once
/// The catchsim replay file: an MCAP file (profile "catchsim") holding one trial.
///
/// - Metadata "catchsim.header": format_version, catchsim_version, build fingerprint, the full
///   resolved trial configuration (JSON), seed, index, planner and the throw (JSON); for a trial
///   from a recording, also "recorded": its flight (JSON).
/// - Attachments: the robot's URDF ("robot.urdf") and its kinematic config ("robot.json"), the
///   recorded inputs a replay re-simulates from.
/// - /catchsim/state: the exact simulation state every 10 ms as kStateDoubles little-endian
///   doubles (JSON cannot carry NaN or every bit); the layout is in the channel's metadata.
/// - JSON channels, each with its JSON schema: /catchsim/ball, /catchsim/observation,
///   /catchsim/estimate, /catchsim/plan, /catchsim/joints (every joint by name, every 10 ms, to
///   plot), /catchsim/outcome; and Foxglove's /tf (foxglove.FrameTransforms: the robot's link
///   tree under "world"), /scene (foxglove.SceneUpdate: ball, observation trail, prediction, catch
///   point; each message whole, so a seek shows everything) and /robot (foxglove.SceneUpdate, one
///   message: the links' visuals, meshes embedded, locked to their /tf frames), with Foxglove's
///   published schemas, so a trial plays in 3D in Foxglove or Lichtblick.
///
/// - Optional, when a trial's camera frames were asked for: /cameraK/image (foxglove.RawImage,
///   rgb8), /cameraK/depth (foxglove.RawImage, 16UC1 in mm, 0 invalid, as a RealSense gives it),
///   /cameraK/calibration (foxglove.CameraCalibration, once) and /cameraK/detections
///   (foxglove.ImageAnnotations) for camera K of the configuration. For viewers: this reader skips
///   them, and a replay re-simulates without them.
///
/// Format versions: 2 (this one); 1 had stub schemas for /tf and /scene, a flat /tf, no /robot and
/// /catchsim/joints as arrays at 50 Hz. Version 1 files are still read and verified (their state
/// channel and header are the same); only their viewing differs.
///
/// This layer knows the format, not the physics: payloads arrive serialised.

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "catchsim/replays/mcap.hpp"

namespace catchsim::replay {

/// 3: /catchsim/contacts, the ball's bounces.
inline constexpr int kFormatVersion = 3;
/// The oldest version this reader reads.
inline constexpr int kOldestFormatVersion = 1;
inline constexpr const char* kProfile = "catchsim";
inline constexpr const char* kHeaderName = "catchsim.header";

/// One named block of a State: `width` doubles from `offset`, in `unit` (a joint block's unit is
/// the arm's, then the base's).
struct StateBlock {
  const char* name;
  int offset, width;
  const char* unit;
};
/// The State's one layout, block after block: t, the ball's position and velocity, then for the
/// 8 joints q, qd, q_ref, qd_ref and the motors' velocity command. The recorder, the readers, the
/// figures and the Python package take their offsets from it; the file's channel metadata holds
/// its field names, checked on every read.
inline constexpr std::array<StateBlock, 8> kStateLayout{{{"t", 0, 1, "s"},
                                                         {"ball_p", 1, 3, "m"},
                                                         {"ball_v", 4, 3, "m/s"},
                                                         {"q", 7, 8, "rad, m"},
                                                         {"qd", 15, 8, "rad/s, m/s"},
                                                         {"q_ref", 23, 8, "rad, m"},
                                                         {"qd_ref", 31, 8, "rad/s, m/s"},
                                                         {"cmd", 39, 8, "rad/s, m/s"}}};
inline constexpr int kStateDoubles = kStateLayout.back().offset + kStateLayout.back().width;
using State = std::array<double, kStateDoubles>;

constexpr bool state_layout_is_contiguous() {
  int at = 0;
  for (const StateBlock& b : kStateLayout) {
    if (b.offset != at || b.width < 1) return false;
    at += b.width;
  }
  return true;
}
static_assert(state_layout_is_contiguous(), "the state's blocks must follow each other");

/// The block named `name`; std::logic_error when there is none (a caller's mistake, not input's).
const StateBlock& state_block(std::string_view name);
/// "t", "ball_p[0]", ..., "cmd[7]": the field at position i of a State.
std::string state_field(int i);

/// JSON channels, in the order they are registered: catchsim's own (kOwnTopics), then Foxglove's.
enum class Topic { Ball, Observation, Estimate, Plan, Joints, Outcome, Contacts, FrameTransforms, SceneUpdate, Robot };
inline constexpr std::size_t kJsonTopics = 10;
inline constexpr std::size_t kOwnTopics = 7;
const char* topic_name(Topic topic);
/// The JSON schema of each of catchsim's own channels (Ball to Contacts), from the layer that
/// knows their messages; Foxglove's channels get Foxglove's published schemas.
using ChannelSchemas = std::array<std::string, kOwnTopics>;

struct Header {
  int format_version = kFormatVersion;
  std::string catchsim_version;
  std::string fingerprint;
  std::string config_json;
  std::string throw_json;
  /// A trial from a recording: its flight (samples, the file's hash, the throw id) as JSON, which
  /// the replay re-simulates from; empty for a synthetic throw (and no "recorded" key written).
  std::string recorded_json;
  std::string planner;
  std::uint64_t seed = 0, index = 0;
};

/// A camera's optional channels.
enum class CameraTopic { Image, Depth, Calibration, Detections };

class Writer {
 public:
  /// Creates the file and writes the header, the two robot attachments and the channels.
  Writer(const std::string& path, const Header& header, const std::string& urdf, const std::string& robot_json,
         const ChannelSchemas& schemas);
  void state(const State& s);
  void json(Topic topic, double t, const std::string& payload);
  /// A message on camera `camera`'s channel `topic`, which its first message adds.
  void camera(std::size_t camera, CameraTopic topic, double t, const std::string& payload);
  /// Writes the summary; InputError naming the file on a failed write.
  void close();
  std::uint64_t bytes_written() const { return mcap_.bytes_written(); }

 private:
  mcap::Writer mcap_;
  std::uint16_t state_channel_ = 0;
  std::array<std::uint16_t, kJsonTopics> json_channels_{};
  std::array<std::uint16_t, 3> camera_schemas_{};  ///< RawImage, CameraCalibration, ImageAnnotations; 0: not yet added
  std::vector<std::array<int, 4>> camera_channels_;  ///< per camera and CameraTopic; -1: not yet added
};

struct Replay {
  std::string path;
  Header header;
  std::string urdf, robot_json;
  std::vector<State> states;
  /// Each JSON channel's messages in order: (time s, payload).
  std::array<std::vector<std::pair<double, std::string>>, kJsonTopics> messages;
  bool complete = true;
  std::string salvage_note;
  mcap::File file;

  const std::vector<std::pair<double, std::string>>& of(Topic t) const {
    return messages[static_cast<std::size_t>(t)];
  }
};

/// Reads a replay; FormatError / InputError naming the file and the record, message or field on
/// anything damaged, missing or unsupported. With salvage, a cut-short file yields what is intact.
Replay read(const std::string& path, const mcap::ReadOptions& options = {});
/// The same from a file already read (e.g. mcap::read_bytes); `path` names it in errors.
Replay parse(mcap::File file, const std::string& path);

/// Nanoseconds of simulated time, as MCAP log times.
std::uint64_t to_ns(double t);

}  // namespace catchsim::replay
