#pragma once
/// The CDR encoding (OMG XCDR version 1, as ROS 2's rmw serializes) of the few ROS 2 messages a
/// recorded ball arrives in: builtin_interfaces/msg/Time, std_msgs/msg/Header,
/// geometry_msgs/msg/PointStamped, PoseStamped, TransformStamped and tf2_msgs/msg/TFMessage.
/// Written from the specification, not generated from the .msg files.
///
/// A message is a 4-byte encapsulation header (0x00 0x01: little-endian CDR, 0x00 0x00: big-endian;
/// two option bytes, ignored) and then the payload. Each primitive is aligned to its size counted
/// from the payload's start; a string is a uint32 length counting its NUL, the bytes, the NUL; a
/// sequence is a uint32 count and the elements. Decoding bounds every length and count by the bytes
/// left, and allows at most 3 bytes after the last field (the padding writers add); anything else
/// is an InputError "CDR TYPE: offset N: FIELD: what", N counted from the message's first byte.

#include "catchsim/robot/types.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace catchsim::cdr {

enum class Endian { Little, Big };

/// builtin_interfaces/msg/Time
struct Time {
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;  ///< [0, 1e9) in a valid stamp (not checked by the codec)
};

/// std_msgs/msg/Header
struct Header {
  Time stamp;
  std::string frame_id;
};

/// geometry_msgs/msg/Point, and Vector3 (the same three float64)
struct Point {
  double x = 0.0, y = 0.0, z = 0.0;
};

/// geometry_msgs/msg/Quaternion
struct Quaternion {
  double x = 0.0, y = 0.0, z = 0.0, w = 1.0;
};

/// geometry_msgs/msg/PointStamped
struct PointStamped {
  Header header;
  Point point;
};

/// geometry_msgs/msg/Pose
struct Pose {
  Point position;
  Quaternion orientation;
};

/// geometry_msgs/msg/PoseStamped
struct PoseStamped {
  Header header;
  Pose pose;
};

/// geometry_msgs/msg/Transform
struct Transform {
  Point translation;  ///< a geometry_msgs/msg/Vector3
  Quaternion rotation;
};

/// geometry_msgs/msg/TransformStamped
struct TransformStamped {
  Header header;  ///< frame_id: the parent frame
  std::string child_frame_id;
  Transform transform;
};

/// tf2_msgs/msg/TFMessage
struct TFMessage {
  std::vector<TransformStamped> transforms;
};

/// The ROS 2 type names ("pkg/msg/Type"), as a bag's schema names them.
constexpr const char* kTime = "builtin_interfaces/msg/Time";
constexpr const char* kHeader = "std_msgs/msg/Header";
constexpr const char* kPointStamped = "geometry_msgs/msg/PointStamped";
constexpr const char* kPoseStamped = "geometry_msgs/msg/PoseStamped";
constexpr const char* kTransformStamped = "geometry_msgs/msg/TransformStamped";
constexpr const char* kTFMessage = "tf2_msgs/msg/TFMessage";

/// The whole message, header included.
std::string encode(const Time& m, Endian endian = Endian::Little);
std::string encode(const Header& m, Endian endian = Endian::Little);
std::string encode(const PointStamped& m, Endian endian = Endian::Little);
std::string encode(const PoseStamped& m, Endian endian = Endian::Little);
std::string encode(const TransformStamped& m, Endian endian = Endian::Little);
std::string encode(const TFMessage& m, Endian endian = Endian::Little);

/// Decodes a whole message (either byte order) into `m`; InputError on any damage.
void decode(const std::string& bytes, Time& m);
void decode(const std::string& bytes, Header& m);
void decode(const std::string& bytes, PointStamped& m);
void decode(const std::string& bytes, PoseStamped& m);
void decode(const std::string& bytes, TransformStamped& m);
void decode(const std::string& bytes, TFMessage& m);

/// The type's definition as rosbag2 stores it in a bag's schema (encoding "ros2msg"): its .msg
/// text, then each type it uses after a line of 80 '=' and "MSG: pkg/Type". InputError for a
/// type outside the six above and the geometry_msgs they are made of.
std::string ros2msg_definition(const std::string& type);

}  // namespace catchsim::cdr
