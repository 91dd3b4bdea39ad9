// ROS 2 bags as recordings: the CDR codec (both byte orders, alignment, every damage refused),
// the bag reader's checks, the writer read back, and the dispatcher between bags and CSV.

#include "catchsim/recordings/recording_ros2.hpp"
#include "catchsim/replays/cdr.hpp"
#include "catchsim/replays/mcap.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

namespace catchsim {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

template <class T>
std::string decode_error(const std::string& bytes) {
  try {
    T m;
    cdr::decode(bytes, m);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

cdr::Header header(std::int32_t sec, std::uint32_t nanosec, const std::string& frame = "world") {
  cdr::Header h;
  h.stamp = {sec, nanosec};
  h.frame_id = frame;
  return h;
}

cdr::TransformStamped transform(const std::string& child, double x, double y, double z) {
  cdr::TransformStamped t;
  t.header = header(7, 250000000, "map");
  t.child_frame_id = child;
  t.transform.translation = {x, y, z};
  t.transform.rotation = {0.0, 0.0, 0.6, 0.8};
  return t;
}

void expect_same(const cdr::Header& a, const cdr::Header& b) {
  EXPECT_EQ(a.stamp.sec, b.stamp.sec);
  EXPECT_EQ(a.stamp.nanosec, b.stamp.nanosec);
  EXPECT_EQ(a.frame_id, b.frame_id);
}
void expect_same(const cdr::Point& a, const cdr::Point& b) {
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.z, b.z);
}
void expect_same(const cdr::Quaternion& a, const cdr::Quaternion& b) {
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.z, b.z);
  EXPECT_EQ(a.w, b.w);
}
void expect_same(const cdr::TransformStamped& a, const cdr::TransformStamped& b) {
  expect_same(a.header, b.header);
  EXPECT_EQ(a.child_frame_id, b.child_frame_id);
  expect_same(a.transform.translation, b.transform.translation);
  expect_same(a.transform.rotation, b.transform.rotation);
}

class CdrBothOrders : public ::testing::TestWithParam<cdr::Endian> {};

TEST_P(CdrBothOrders, EveryTypeRoundTrips) {
  const cdr::Endian e = GetParam();
  {
    const cdr::Time in{-5, 999999999};
    cdr::Time out;
    cdr::decode(cdr::encode(in, e), out);
    EXPECT_EQ(out.sec, -5);
    EXPECT_EQ(out.nanosec, 999999999u);
  }
  {
    cdr::Header out;
    cdr::decode(cdr::encode(header(1, 2, "odom"), e), out);
    expect_same(out, header(1, 2, "odom"));
  }
  {
    const cdr::PointStamped in{header(1700000000, 123456789, "world"), {1.5, -2.25, 1e-300}};
    cdr::PointStamped out;
    cdr::decode(cdr::encode(in, e), out);
    expect_same(out.header, in.header);
    expect_same(out.point, in.point);
  }
  {
    cdr::PoseStamped in;
    in.header = header(3, 4, "");
    in.pose.position = {0.1, 0.2, 0.3};
    in.pose.orientation = {0.5, 0.5, 0.5, 0.5};
    cdr::PoseStamped out;
    cdr::decode(cdr::encode(in, e), out);
    expect_same(out.header, in.header);
    expect_same(out.pose.position, in.pose.position);
    expect_same(out.pose.orientation, in.pose.orientation);
  }
  {
    const cdr::TransformStamped in = transform("ball", 1, 2, 3);
    cdr::TransformStamped out;
    cdr::decode(cdr::encode(in, e), out);
    expect_same(out, in);
  }
  {
    const cdr::TFMessage in{{transform("hand", 4, 5, 6), transform("ball_with_a_longer_name", 7, 8, 9)}};
    cdr::TFMessage out;
    cdr::decode(cdr::encode(in, e), out);
    ASSERT_EQ(out.transforms.size(), 2u);
    expect_same(out.transforms[0], in.transforms[0]);
    expect_same(out.transforms[1], in.transforms[1]);
  }
  {
    cdr::TFMessage out{{transform("stale", 0, 0, 0)}};
    cdr::decode(cdr::encode(cdr::TFMessage{}, e), out);
    EXPECT_TRUE(out.transforms.empty());
  }
}

INSTANTIATE_TEST_SUITE_P(Cdr, CdrBothOrders, ::testing::Values(cdr::Endian::Little, cdr::Endian::Big),
                         [](const ::testing::TestParamInfo<cdr::Endian>& param) {
                           return std::string(param.param == cdr::Endian::Little ? "LittleEndian" : "BigEndian");
                         });

TEST(Cdr, PointStampedLaysOutAsTheSpecSays) {
  const std::string b = cdr::encode(cdr::PointStamped{header(1, 2, "world"), {1.0, 2.0, 3.0}});
  // header 4 | sec 4 | nanosec 4 | length 4 | "world\0" 6 | pad 6 (to 8 from the payload) | 3 x 8
  ASSERT_EQ(b.size(), 4u + 4 + 4 + 4 + 6 + 6 + 24);
  EXPECT_EQ(b.substr(0, 4), std::string("\x00\x01\x00\x00", 4));
  EXPECT_EQ(b.substr(4, 4), std::string("\x01\x00\x00\x00", 4));
  EXPECT_EQ(b.substr(12, 4), std::string("\x06\x00\x00\x00", 4));
  EXPECT_EQ(b.substr(16, 6), std::string("world\0", 6));
  EXPECT_EQ(b.substr(22, 6), std::string(6, '\0'));
  EXPECT_EQ(b.substr(28, 8), std::string("\x00\x00\x00\x00\x00\x00\xf0\x3f", 8));  // 1.0
  const std::string big = cdr::encode(cdr::PointStamped{header(1, 2, "world"), {1.0, 2.0, 3.0}}, cdr::Endian::Big);
  EXPECT_EQ(big.substr(0, 8), std::string("\x00\x00\x00\x00\x00\x00\x00\x01", 8));
  EXPECT_EQ(big.substr(28, 8), std::string("\x3f\xf0\x00\x00\x00\x00\x00\x00", 8));
}

TEST(Cdr, ReadsBigEndianBytesMadeByHand) {
  // TFMessage, big-endian: one transform, frame "" (length 1), child "b" (length 2).
  std::string b("\x00\x00\x00\x00", 4);
  b += std::string("\x00\x00\x00\x01", 4);              // count
  b += std::string("\xff\xff\xff\xfe", 4);              // sec = -2
  b += std::string("\x3b\x9a\xc9\xff", 4);              // nanosec = 999999999
  b += std::string("\x00\x00\x00\x01\x00", 5);          // frame_id ""
  b += std::string(3, '\0');                            // to 4
  b += std::string("\x00\x00\x00\x02" "b\0", 6);        // child_frame_id "b"
  b += std::string(6, '\0');                            // to 8: payload offset 26 -> 32
  for (double v : {1.0, 2.0, 3.0, 0.0, 0.0, 0.0, 1.0}) {
    std::uint64_t u;
    std::memcpy(&u, &v, sizeof u);
    for (int i = 7; i >= 0; --i) b.push_back(static_cast<char>((u >> (8 * i)) & 0xff));
  }
  cdr::TFMessage m;
  cdr::decode(b, m);
  ASSERT_EQ(m.transforms.size(), 1u);
  EXPECT_EQ(m.transforms[0].header.stamp.sec, -2);
  EXPECT_EQ(m.transforms[0].header.stamp.nanosec, 999999999u);
  EXPECT_EQ(m.transforms[0].header.frame_id, "");
  EXPECT_EQ(m.transforms[0].child_frame_id, "b");
  EXPECT_EQ(m.transforms[0].transform.translation.z, 3.0);
  EXPECT_EQ(m.transforms[0].transform.rotation.w, 1.0);
}

TEST(Cdr, AlignsDoublesAfterStringsOfEveryLength) {
  for (std::size_t n = 0; n < 20; ++n) {
    for (cdr::Endian e : {cdr::Endian::Little, cdr::Endian::Big}) {
      const cdr::PointStamped in{header(1, 2, std::string(n, 'f')), {1.0 + static_cast<double>(n), -2.0, 3.0}};
      const std::string b = cdr::encode(in, e);
      // The doubles start at the first multiple of 8 after the string, counted from the payload.
      const std::size_t string_end = 12 + n + 1;
      EXPECT_EQ(b.size(), 4 + (string_end + 7) / 8 * 8 + 24) << n;
      cdr::PointStamped out;
      cdr::decode(b, out);
      EXPECT_EQ(out.header.frame_id, in.header.frame_id);
      EXPECT_EQ(out.point.x, in.point.x);
      // Every cut of a valid message is refused, never read past.
      for (std::size_t cut = 0; cut < b.size(); ++cut)
        EXPECT_THAT(decode_error<cdr::PointStamped>(b.substr(0, cut)), StartsWith("CDR geometry_msgs/msg/PointStamped"))
            << n << " cut at " << cut;
    }
  }
}

TEST(Cdr, AcceptsAnEmptyStringWithoutItsNul) {
  std::string b("\x00\x01\x00\x00", 4);
  b += std::string(8, '\0');  // stamp
  b += std::string(4, '\0');  // frame_id length 0
  cdr::Header h;
  cdr::decode(b, h);
  EXPECT_EQ(h.frame_id, "");
}

TEST(Cdr, AllowsUpToThreeBytesOfTrailingPadding) {
  const std::string b = cdr::encode(header(1, 2, "ab"));
  cdr::Header h;
  for (std::size_t pad = 0; pad <= 3; ++pad) EXPECT_NO_THROW(cdr::decode(b + std::string(pad, '\0'), h)) << pad;
  EXPECT_THAT(decode_error<cdr::Header>(b + std::string(4, '\0')),
              HasSubstr("offset 19: end: 4 bytes after the last field (at most 3 of padding are allowed)"));
}

TEST(Cdr, RefusesATruncatedPayloadNamingTheField) {
  const std::string b = cdr::encode(cdr::PointStamped{header(1, 2, "world"), {1.0, 2.0, 3.0}});
  EXPECT_EQ(decode_error<cdr::PointStamped>(b.substr(0, b.size() - 1)),
            "CDR geometry_msgs/msg/PointStamped: offset 44: point.z: needs 8 bytes, only 7 left (the message is cut "
            "short)");
  EXPECT_EQ(decode_error<cdr::PointStamped>(b.substr(0, 9)),
            "CDR geometry_msgs/msg/PointStamped: offset 8: header.stamp.nanosec: needs 4 bytes, only 1 left (the "
            "message is cut short)");
  EXPECT_THAT(decode_error<cdr::PointStamped>(b.substr(0, 24)), HasSubstr("offset 22: point.x: the message ends inside the padding"));
}

TEST(Cdr, RefusesASequenceCountBeyondTheBytesLeft) {
  std::string b = cdr::encode(cdr::TFMessage{{transform("ball", 1, 2, 3)}});
  b[4] = '\xff';
  b[5] = '\xff';
  b[6] = '\xff';
  b[7] = '\x7f';
  EXPECT_THAT(decode_error<cdr::TFMessage>(b),
              HasSubstr("CDR tf2_msgs/msg/TFMessage: offset 4: transforms: sequence count 2147483647 needs at least 72 "
                        "bytes each, only"));
  // Two elements' worth of count over one element's bytes.
  b[4] = '\x02';
  b[5] = b[6] = b[7] = '\0';
  EXPECT_THAT(decode_error<cdr::TFMessage>(b), HasSubstr("transforms: sequence count 2 needs at least 72 bytes each"));
}

TEST(Cdr, RefusesBadStringLengths) {
  std::string b = cdr::encode(cdr::TFMessage{{transform("ball", 1, 2, 3)}});
  // The first transform's frame_id length (payload offset 12, after the count and the stamp).
  std::string huge = b;
  huge[16] = '\x00';
  huge[17] = '\x00';
  huge[18] = '\x00';
  huge[19] = '\x10';
  EXPECT_THAT(decode_error<cdr::TFMessage>(huge),
              HasSubstr("offset 16: transforms[0].header.frame_id: string length 268435456 is more than the"));
  std::string no_nul = b;
  no_nul[23] = 'x';  // "map\0" -> "mapx"
  EXPECT_THAT(decode_error<cdr::TFMessage>(no_nul),
              HasSubstr("offset 16: transforms[0].header.frame_id: string of length 4 does not end in a NUL"));
  std::string inner_nul = b;
  inner_nul[21] = '\0';
  EXPECT_THAT(decode_error<cdr::TFMessage>(inner_nul), HasSubstr("string of length 4 holds a NUL"));
}

TEST(Cdr, RefusesOtherEncapsulations) {
  const std::string b = cdr::encode(cdr::Time{1, 2});
  EXPECT_EQ(decode_error<cdr::Time>(""),
            "CDR builtin_interfaces/msg/Time: offset 0: encapsulation: a message needs its 4-byte encapsulation "
            "header, got 0 bytes");
  EXPECT_THAT(decode_error<cdr::Time>(b.substr(0, 3)), HasSubstr("got 3 bytes"));
  EXPECT_THAT(decode_error<cdr::Time>(std::string("\x00\x07\x00\x00", 4) + b.substr(4)),
              HasSubstr("encapsulation: representation 0x0007 is XCDR version 2; this reader takes plain CDR"));
  EXPECT_THAT(decode_error<cdr::Time>(std::string("\x00\x03\x00\x00", 4) + b.substr(4)),
              HasSubstr("representation 0x0003 is parameter-list CDR"));
  EXPECT_THAT(decode_error<cdr::Time>(std::string("\x01\x00\x00\x00", 4) + b.substr(4)),
              HasSubstr("representation 0x0100 is not one of CDR"));
}

TEST(Cdr, DefinitionsAreConcatenatedAsRosbag2StoresThem) {
  const std::string sep = "================================================================================\n";
  EXPECT_EQ(cdr::ros2msg_definition(cdr::kPoseStamped),
            "std_msgs/Header header\nPose pose\n" + sep + "MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n" +
                sep + "MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n" + sep +
                "MSG: geometry_msgs/Pose\nPoint position\nQuaternion orientation\n" + sep +
                "MSG: geometry_msgs/Point\nfloat64 x\nfloat64 y\nfloat64 z\n" + sep +
                "MSG: geometry_msgs/Quaternion\nfloat64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n");
  EXPECT_THAT(cdr::ros2msg_definition(cdr::kTFMessage), HasSubstr("MSG: geometry_msgs/Vector3\n"));
  EXPECT_THROW(cdr::ros2msg_definition("sensor_msgs/msg/Imu"), InputError);
}

// ---- Bags ----

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("catchsim_ros2_" + name)).string();
}

/// A bag of one or more topics, each with its type and messages (log time, CDR bytes).
struct Topic {
  std::string name, type, encoding = "cdr";
  std::vector<std::pair<std::uint64_t, std::string>> messages;
};

std::string write_bag(const std::string& name, const std::vector<Topic>& topics) {
  const std::string path = temp_path(name);
  mcap::Writer::Options o;
  o.profile = "ros2";
  mcap::Writer w(path, o);
  for (const Topic& t : topics) {
    const std::uint16_t schema = w.add_schema(t.type, "ros2msg", "");
    const std::uint16_t channel = w.add_channel(schema, t.name, t.encoding);
    for (const auto& [log_time, data] : t.messages) w.write(channel, log_time, log_time, data);
  }
  w.close();
  return path;
}

std::string point(std::int32_t sec, std::uint32_t nanosec, double x, double y = 0.0, double z = 1.0,
                  const std::string& frame = "world") {
  return cdr::encode(cdr::PointStamped{header(sec, nanosec, frame), {x, y, z}});
}

/// Ten PointStamped at 100 Hz from 3.5 s, logged 1 ms after their stamps.
Topic points(const std::string& name = "/ball") {
  Topic t{name, cdr::kPointStamped, "cdr", {}};
  for (int k = 0; k < 10; ++k)
    t.messages.push_back({3510000000ull + 10000000ull * k, point(3, 500000000 + 10000000 * k, 0.1 * k)});
  return t;
}

std::string read_error(const std::string& path, const Ros2Options& options, const RecordingFrame& frame = {}) {
  try {
    (void)read_recording(path, frame, options);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

Ros2Options topic(const std::string& name, const std::string& child = "") {
  Ros2Options o;
  o.topic = name;
  o.child_frame = child;
  return o;
}

TEST(Ros2Bag, ReadsPointStampedByStamp) {
  const std::string path = write_bag("points.mcap", {points(), points("/other")});
  const Recording r = read_recording_ros2(path, RecordingFrame{}, topic("/ball"));
  EXPECT_EQ(r.source, path);
  EXPECT_FALSE(r.has_throw_ids);
  ASSERT_EQ(r.samples.size(), 10u);
  for (int k = 0; k < 10; ++k) {
    EXPECT_EQ(r.samples[k].t, 3.0 + (500000000 + 10000000 * k) * 1e-9);
    EXPECT_EQ(r.samples[k].p_W, Eigen::Vector3d(0.1 * k, 0.0, 1.0));
    EXPECT_EQ(r.samples[k].line, k + 1);
    EXPECT_EQ(r.samples[k].throw_id, -1);
  }
  Ros2Options by_log = topic("/ball");
  by_log.log_time = true;
  EXPECT_NEAR(read_recording_ros2(path, RecordingFrame{}, by_log).samples[2].t, 3.53, 1e-12);
}

TEST(Ros2Bag, TakesMessagesInLogTimeOrder) {
  Topic t = points();
  std::swap(t.messages[2], t.messages[7]);  // stored out of order, logged in order
  const Recording r = read_recording_ros2(write_bag("shuffled.mcap", {t}), RecordingFrame{}, topic("/ball"));
  for (std::size_t k = 1; k < r.samples.size(); ++k) EXPECT_GT(r.samples[k].t, r.samples[k - 1].t);
}

TEST(Ros2Bag, PlacesPositionsInTheWorldLikeTheCsv) {
  RecordingFrame frame;
  frame.unit = 0.001;
  frame.y_up = true;
  frame.offset = Eigen::Vector3d(1, 2, 0);
  Topic t{"/mm", cdr::kPoseStamped, "cdr", {}};
  cdr::PoseStamped m;
  m.header = header(1, 0);
  m.pose.position = {100.0, 1500.0, -200.0};
  t.messages.push_back({1, cdr::encode(m, cdr::Endian::Big)});
  const Recording r = read_recording_ros2(write_bag("mm.mcap", {t}), frame, topic("/mm"));
  EXPECT_TRUE(r.samples[0].p_W.isApprox(frame.to_world(Eigen::Vector3d(100.0, 1500.0, -200.0))));
  EXPECT_TRUE(r.samples[0].p_W.isApprox(Eigen::Vector3d(1.1, 2.2, 1.5)));
}

TEST(Ros2Bag, PicksTheChildFrameFromTf) {
  Topic tf{"/tf", cdr::kTFMessage, "cdr", {}};
  Topic one{"/tf_one", cdr::kTransformStamped, "cdr", {}};
  for (int k = 0; k < 5; ++k) {
    cdr::TFMessage m{{transform("hand", 9, 9, 9), transform("ball", k, 2, 3)}};
    for (cdr::TransformStamped& t : m.transforms) t.header.stamp.nanosec = 10000000u * k;
    tf.messages.push_back({static_cast<std::uint64_t>(k + 1), cdr::encode(m)});
    one.messages.push_back({static_cast<std::uint64_t>(k + 1), cdr::encode(m.transforms[k % 2])});
  }
  const std::string path = write_bag("tf.mcap", {tf, one});
  const Recording r = read_recording_ros2(path, RecordingFrame{}, topic("/tf", "ball"));
  ASSERT_EQ(r.samples.size(), 5u);
  EXPECT_EQ(r.samples[3].p_W, Eigen::Vector3d(3, 2, 3));
  EXPECT_DOUBLE_EQ(r.samples[3].t, 7.03);
  EXPECT_EQ(read_recording_ros2(path, RecordingFrame{}, topic("/tf_one", "ball")).samples.size(), 2u);
  EXPECT_EQ(read_error(path, topic("/tf")),
            path + ": topic /tf (tf2_msgs/msg/TFMessage) needs --child-frame naming the ball's; its child frames are "
                   "'ball', 'hand'");
  EXPECT_EQ(read_error(path, topic("/tf", "cup")),
            path + ": topic /tf has no transform with child frame 'cup'; its child frames are 'ball', 'hand'");
  RecordingFrame frame;
  frame.frame = "world";
  EXPECT_THAT(read_error(path, topic("/tf", "ball"), frame),
              HasSubstr(path + ": message 1 (log time 1e-09 s): transforms[1].header.frame_id: 'map', expected 'world'"));
}

TEST(Ros2Bag, NamesTheTopicsWhenOneIsMissing) {
  Topic imu{"/imu", "sensor_msgs/msg/Imu", "cdr", {{1, "x"}}};
  const std::string path = write_bag("missing.mcap", {points(), imu});
  EXPECT_EQ(read_error(path, topic("/ball_point")),
            path + ": no topic '/ball_point' in the bag; it has /ball (geometry_msgs/msg/PointStamped, 10 messages), "
                   "/imu (sensor_msgs/msg/Imu, 1 message)");
  EXPECT_THAT(read_error(path, topic("")), HasSubstr(path + ": a ROS 2 bag needs --topic naming the ball's topic; the bag has /ball ("));
  EXPECT_EQ(read_error(path, topic("/imu")),
            path + ": topic /imu: type 'sensor_msgs/msg/Imu' is not one catchsim reads (geometry_msgs/msg/PointStamped, "
                   "geometry_msgs/msg/PoseStamped, geometry_msgs/msg/TransformStamped, tf2_msgs/msg/TFMessage)");
  EXPECT_EQ(read_error(path, topic("/ball", "ball")),
            path + ": --child-frame ('ball') applies to TF topics; /ball is geometry_msgs/msg/PointStamped");
}

TEST(Ros2Bag, RefusesOtherMessageEncodings) {
  Topic t = points();
  t.encoding = "json";
  const std::string path = write_bag("json.mcap", {t});
  EXPECT_EQ(read_error(path, topic("/ball")),
            path + ": topic /ball: message encoding 'json', expected 'cdr' (the ROS 2 serialization)");
}

/// "PATH: message N (log time T s): " for message N of points(), whose log time is 3.5 s + N * 10 ms.
std::string message(const std::string& path, int n) {
  return path + ": message " + std::to_string(n) + " (log time " + format_value(3.0 + (500000000 + 10000000 * n) * 1e-9) +
         " s): ";
}
std::string stamp(std::uint32_t nanosec) { return format_value(3.0 + nanosec * 1e-9); }

TEST(Ros2Bag, NamesEachBadMessage) {
  Topic t = points();
  t.messages[3].second = point(3, 510000000, 0.3);  // goes back
  t.messages[5].second = point(3, 540000000, 0.5);  // the stamp of message 5
  t.messages[6].second = point(3, 560000000, std::numeric_limits<double>::quiet_NaN());
  t.messages[7].second = t.messages[7].second.substr(0, 30);  // cut short
  t.messages[8].second = point(3, 1000000000, 0.8);           // nanosec out of range
  const std::string path = write_bag("bad.mcap", {t});
  const std::string e = read_error(path, topic("/ball"));
  EXPECT_THAT(e, StartsWith(path + ": 5 bad messages\n"));
  EXPECT_THAT(e, HasSubstr(message(path, 4) + "t = " + stamp(510000000) + " s does not follow " + stamp(520000000) +
                           " s (message 3): stamps must increase"));
  EXPECT_THAT(e, HasSubstr(message(path, 6) + "t = " + stamp(540000000) + " s does not follow " + stamp(540000000) +
                           " s (message 5)"));
  EXPECT_THAT(e, HasSubstr(message(path, 7) + "point.x = nan is not a finite number"));
  EXPECT_THAT(e, HasSubstr(message(path, 8) +
                           "CDR geometry_msgs/msg/PointStamped: offset 28: point.x: needs 8 bytes, only 2 left"));
  EXPECT_THAT(e, HasSubstr(message(path, 9) + "header.stamp.nanosec = 1000000000 is not below 1e9"));
}

TEST(Ros2Bag, AGapIsNoErrorButAnotherFrameIs) {
  // A bag has no throw ids: the ball out of view between throws leaves gaps the cut handles.
  Topic t = points();
  t.messages[9].second = point(4, 200000000, 0.9);
  const std::string path = write_bag("gap.mcap", {t});
  const Recording r = read_recording(path, RecordingFrame{}, topic("/ball"));
  ASSERT_EQ(r.samples.size(), 10u);
  EXPECT_EQ(r.samples[9].t, 4.0 + 200000000 * 1e-9);
  RecordingFrame frame;
  frame.frame = "mocap";
  EXPECT_THAT(read_error(path, topic("/ball"), frame),
              HasSubstr("10 bad messages\n  " + message(path, 1) + "header.frame_id: 'world', expected 'mocap'"));
}

TEST(Ros2Bag, WriterOutputReadsBackForEveryType) {
  std::vector<RecordedSample> samples(50);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const double i = static_cast<double>(k);
    samples[k].t = 0.004 * i + 1e-3;
    samples[k].p_W = Eigen::Vector3d(1.0 / 3.0 + i, -2.0 * i, std::sqrt(2.0));
  }
  for (const char* type : {cdr::kPointStamped, cdr::kPoseStamped, cdr::kTransformStamped, cdr::kTFMessage}) {
    Ros2WriteOptions o;
    o.type = type;
    o.topic = "/exported";
    o.t_offset = 100.0;
    const std::string path = temp_path("written.bag");  // not .mcap: the content says it is a bag
    write_recording_ros2(path, samples, o);
    const bool tf = std::string(type) == cdr::kTFMessage || std::string(type) == cdr::kTransformStamped;
    RecordingFrame frame;
    frame.frame = "world";
    const Recording r = read_recording(path, frame, topic("/exported", tf ? "ball" : ""));
    ASSERT_EQ(r.samples.size(), samples.size()) << type;
    for (std::size_t k = 0; k < samples.size(); ++k) {
      EXPECT_NEAR(r.samples[k].t, samples[k].t + 100.0, 1e-12) << type;
      EXPECT_EQ(r.samples[k].p_W, samples[k].p_W) << type;
    }
    const mcap::File f = mcap::read_file(path);
    EXPECT_EQ(f.profile, "ros2");
    EXPECT_EQ(f.schemas.begin()->second.encoding, "ros2msg");
    EXPECT_EQ(f.schemas.begin()->second.data, cdr::ros2msg_definition(type));
    EXPECT_EQ(f.messages[3].log_time, 100013000000ull);
    EXPECT_EQ(f.messages[3].publish_time, 100013000000ull);
  }
}

TEST(Ros2Bag, WriterRefusesWhatABagCannotHold) {
  std::vector<RecordedSample> samples(3);
  samples[1].t = 0.5;
  samples[2].t = 0.5;
  const std::string path = temp_path("refused.mcap");
  auto error = [&](const std::vector<RecordedSample>& s, const Ros2WriteOptions& o) {
    try {
      write_recording_ros2(path, s, o);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error(samples, {}),
            path + ": sample 2 (t = 0.5 s): stamp 500000000 ns does not follow 500000000 ns: stamps must increase");
  samples[2].t = 0.6;
  Ros2WriteOptions before_zero;
  before_zero.t_offset = -0.1;
  EXPECT_THAT(error(samples, before_zero), HasSubstr("sample 0 (t = 0 s): stamp -0.1 s is outside builtin_interfaces/Time"));
  Ros2WriteOptions imu;
  imu.type = "sensor_msgs/msg/Imu";
  EXPECT_THAT(error(samples, imu), HasSubstr("cannot write type 'sensor_msgs/msg/Imu'"));
  samples[1].p_W.x() = std::numeric_limits<double>::infinity();
  EXPECT_THAT(error(samples, {}), HasSubstr("sample 1 (t = 0.5 s): the position is not finite"));
}

TEST(Ros2Bag, DispatcherChoosesByContentThenExtension) {
  const std::string csv = temp_path("plain.csv");
  std::ofstream(csv) << "t,x,y,z\n0,1,2,3\n0.01,1,2,3\n";
  EXPECT_EQ(read_recording(csv, RecordingFrame{}, Ros2Options{}).samples.size(), 2u);
  EXPECT_EQ(read_error(csv, topic("/ball")),
            csv + ": --topic applies to ROS 2 bags (MCAP), and this file is read as a CSV recording");
  Ros2Options log_time;
  log_time.log_time = true;
  EXPECT_THAT(read_error(csv, log_time), HasSubstr("--log-time applies to ROS 2 bags"));
  // A bag under another name is still a bag, and a .mcap that is not one is an MCAP error.
  const std::string bag = write_bag("bag.csv", {points()});
  EXPECT_EQ(read_recording(bag, RecordingFrame{}, topic("/ball")).samples.size(), 10u);
  const std::string fake = temp_path("fake.mcap");
  std::ofstream(fake) << "t,x,y,z\n0,1,2,3\n";
  EXPECT_THAT(read_error(fake, topic("/ball")), HasSubstr(fake + ": offset 0: not an MCAP file (bad magic)"));
}

}  // namespace
}  // namespace catchsim
