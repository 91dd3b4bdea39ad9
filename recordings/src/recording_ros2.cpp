#include "catchsim/recordings/recording_ros2.hpp"

#include "catchsim/replays/cdr.hpp"
#include "catchsim/replays/mcap.hpp"
#include "catchsim/core/fields.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <set>

namespace catchsim {
namespace {

constexpr const char* kTypes[] = {cdr::kPointStamped, cdr::kPoseStamped, cdr::kTransformStamped, cdr::kTFMessage};
constexpr char kMcapMagic[8] = {'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};
/// What `ros2 bag record` offers as the channel's QoS (reliable, volatile, no deadline): players
/// read it, catchsim does not.
constexpr const char* kQos =
    "- history: 3\n  depth: 0\n  reliability: 1\n  durability: 2\n  deadline:\n    sec: 2147483647\n"
    "    nsec: 4294967295\n  lifespan:\n    sec: 2147483647\n    nsec: 4294967295\n  liveliness: 1\n"
    "  liveliness_lease_duration:\n    sec: 2147483647\n    nsec: 4294967295\n"
    "  avoid_ros_namespace_conventions: false";

bool supported(const std::string& type) {
  return std::any_of(std::begin(kTypes), std::end(kTypes), [&](const char* t) { return type == t; });
}
bool is_tf(const std::string& type) { return type == cdr::kTFMessage || type == cdr::kTransformStamped; }

std::string supported_list() {
  std::string s;
  for (const char* t : kTypes) s += (s.empty() ? "" : ", ") + std::string(t);
  return s;
}

std::string joined(const std::set<std::string>& names) {
  if (names.empty()) return "none";
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "'" : ", '") + n + "'";
  return s;
}

std::string type_of(const mcap::File& f, const mcap::Channel& c) {
  const auto s = f.schemas.find(c.schema_id);
  return c.schema_id == 0 || s == f.schemas.end() ? "" : s->second.name;
}

/// "/a (pkg/msg/T, 12 messages), /b (...)", for the messages naming a missing topic.
std::string topics_of(const mcap::File& f, const std::map<std::uint16_t, std::size_t>& counts) {
  std::string s;
  for (const auto& [id, c] : f.channels) {
    const std::string type = type_of(f, c);
    const auto n = counts.find(id);
    const std::size_t count = n == counts.end() ? 0 : n->second;
    s += (s.empty() ? "" : ", ") + fields::shown_word(c.topic) + " (" + (type.empty() ? "no schema" : fields::shown_word(type)) + ", " +
         std::to_string(count) + " message" + (count == 1 ? "" : "s") + ")";
  }
  return s.empty() ? "none" : s;
}

double seconds(std::uint64_t ns) {
  return static_cast<double>(ns / 1000000000u) + static_cast<double>(ns % 1000000000u) * 1e-9;
}

/// The bad messages of a topic, the first 20 listed, as the CSV reader lists bad lines.
class BadMessages {
 public:
  explicit BadMessages(const std::string& path) : path_(path) {}
  void add(std::size_t index, std::uint64_t log_time, const std::string& what) {
    if (++count_ <= 20)
      text_ += "\n  " + path_ + ": message " + std::to_string(index) + " (log time " + format_value(seconds(log_time)) +
               " s): " + what;
  }
  void throw_if_bad() const {
    if (count_ > 0)
      throw InputError(path_ + ": " + std::to_string(count_) + " bad message" + (count_ > 1 ? "s" : "") + text_);
  }

 private:
  std::string path_, text_;
  int count_ = 0;
};

/// One position a message gives, before it is checked.
struct Position {
  const cdr::Header* header;
  const cdr::Point* p;
  std::string header_field, field;  ///< the field paths of the header and the point, for messages
};

/// The decoded message of one of the four types, and the positions in it for `child_frame`.
struct Decoded {
  cdr::PointStamped point;
  cdr::PoseStamped pose;
  cdr::TransformStamped transform;
  cdr::TFMessage tf;

  std::vector<Position> decode(const std::string& type, const std::string& data, const std::string& child_frame,
                               std::set<std::string>& children) {
    std::vector<Position> out;
    if (type == cdr::kPointStamped) {
      cdr::decode(data, point);
      out.push_back({&point.header, &point.point, "header", "point"});
    } else if (type == cdr::kPoseStamped) {
      cdr::decode(data, pose);
      out.push_back({&pose.header, &pose.pose.position, "header", "pose.position"});
    } else if (type == cdr::kTransformStamped) {
      cdr::decode(data, transform);
      children.insert(transform.child_frame_id);
      if (transform.child_frame_id == child_frame)
        out.push_back({&transform.header, &transform.transform.translation, "header", "transform.translation"});
    } else {
      cdr::decode(data, tf);
      for (std::size_t i = 0; i < tf.transforms.size(); ++i) {
        const cdr::TransformStamped& t = tf.transforms[i];
        children.insert(t.child_frame_id);
        const std::string at = "transforms[" + std::to_string(i) + "]";
        if (t.child_frame_id == child_frame)
          out.push_back({&t.header, &t.transform.translation, at + ".header", at + ".transform.translation"});
      }
    }
    return out;
  }
};

/// What is wrong with a position's header and values, or "".
std::string check_position(const Position& pos, const RecordingFrame& frame) {
  const std::string& prefix = pos.header_field;
  if (pos.header->stamp.nanosec >= 1000000000u)
    return prefix + ".stamp.nanosec = " + std::to_string(pos.header->stamp.nanosec) + " is not below 1e9";
  if (!frame.frame.empty() && pos.header->frame_id != frame.frame)
    return prefix + ".frame_id: '" + pos.header->frame_id + "', expected '" + frame.frame + "'";
  const double v[3] = {pos.p->x, pos.p->y, pos.p->z};
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(v[k]))
      return pos.field + "." + "xyz"[k] + " = " + format_value(v[k]) + " is not a finite number";
  return "";
}

/// The sample of message `index`: in the world, timed by its header's stamp or by its log time.
RecordedSample sample_of(const Position& pos, std::uint64_t log_time, std::size_t index, const RecordingFrame& frame,
                         const Ros2Options& options) {
  RecordedSample s;
  s.t = options.log_time ? seconds(log_time)
                         : static_cast<double>(pos.header->stamp.sec) + pos.header->stamp.nanosec * 1e-9;
  s.p_W = frame.to_world(Eigen::Vector3d(pos.p->x, pos.p->y, pos.p->z));
  s.line = static_cast<int>(std::min<std::size_t>(index, 0x7fffffff));
  return s;
}

/// The message type of the bag's topic, which catchsim must read and which must be one; InputError
/// naming the topics the bag has when it is not there.
std::string topic_type(const std::string& path, const mcap::File& f, const std::map<std::uint16_t, std::size_t>& counts,
                       const Ros2Options& options) {
  std::set<std::uint16_t> channels;
  std::string type;
  for (const auto& [id, c] : f.channels) {
    if (c.topic != options.topic) continue;
    const std::string t = type_of(f, c);
    if (c.message_encoding != "cdr")
      throw InputError(path + ": topic " + fields::shown_word(c.topic) + ": message encoding '" + c.message_encoding +
                       "', expected 'cdr' (the ROS 2 serialization)");
    if (!supported(t))
      throw InputError(path + ": topic " + fields::shown_word(c.topic) + ": type '" + (t.empty() ? "(no schema)" : t) +
                       "' is not one catchsim reads (" + supported_list() + ")");
    if (!type.empty() && t != type)
      throw InputError(path + ": topic " + fields::shown_word(c.topic) + " has two types, " + type + " and " + t);
    type = t;
    channels.insert(id);
  }
  if (channels.empty())
    throw InputError(path + ": no topic '" + fields::shown_word(options.topic) + "' in the bag; it has " + topics_of(f, counts));
  if (!is_tf(type) && !options.child_frame.empty())
    throw InputError(path + ": --child-frame ('" + options.child_frame + "') applies to TF topics; " + fields::shown_word(options.topic) +
                     " is " + type);
  return type;
}

}  // namespace

Recording read_recording_ros2(const std::string& path, const RecordingFrame& frame, const Ros2Options& options) {
  if (!(frame.unit > 0.0) || !std::isfinite(frame.unit))
    throw InputError(path + ": the length unit must be finite and > 0, got " + format_value(frame.unit));
  // The topic's payloads only, in one buffer as they are read: held as messages, a one-hour
  // 250 Hz bag took ~260 MB at its peak.
  struct Kept {
    std::uint64_t log_time;
    std::size_t offset, size;
  };
  std::vector<Kept> kept;
  std::string payloads;
  std::map<std::uint16_t, std::size_t> counts;
  mcap::ReadOptions read;
  read.on_message = [&](const mcap::Message& m, const mcap::File& so_far) {
    ++counts[m.channel_id];
    const auto c = so_far.channels.find(m.channel_id);
    if (c == so_far.channels.end() || c->second.topic != options.topic) return;
    kept.push_back({m.log_time, payloads.size(), m.data.size()});
    payloads += m.data;
  };
  const mcap::File f = mcap::read_file(path, read);
  if (options.topic.empty())
    throw InputError(path + ": a ROS 2 bag needs --topic naming the ball's topic; the bag has " +
                     topics_of(f, counts));

  const std::string type = topic_type(path, f, counts, options);

  // Log-time order (file order among equal log times): the order the recorder received them in.
  std::stable_sort(kept.begin(), kept.end(), [](const Kept& a, const Kept& b) { return a.log_time < b.log_time; });
  if (kept.empty()) throw InputError(path + ": topic " + fields::shown_word(options.topic) + " has no messages");

  Recording r;
  r.source = path;
  BadMessages bad(path);
  std::set<std::string> children;
  Decoded d;
  std::size_t previous = 0;  // the message of the last sample kept
  r.samples.reserve(kept.size());
  std::string data;
  for (std::size_t k = 0; k < kept.size(); ++k) {
    const Kept& m = kept[k];
    const std::size_t index = k + 1;
    data.assign(payloads, m.offset, m.size);
    std::vector<Position> positions;
    try {
      positions = d.decode(type, data, options.child_frame, children);
    } catch (const InputError& e) {
      bad.add(index, m.log_time, e.what());
      continue;
    }
    for (const Position& pos : positions) {
      const std::string problem = check_position(pos, frame);
      if (!problem.empty()) {
        bad.add(index, m.log_time, problem);
        continue;
      }
      const RecordedSample s = sample_of(pos, m.log_time, index, frame, options);
      if (!r.samples.empty() && !(s.t > r.samples.back().t)) {
        bad.add(index, m.log_time,
                "t = " + format_value(s.t) + " s does not follow " + format_value(r.samples.back().t) +
                    " s (message " + std::to_string(previous) + "): stamps must increase");
        continue;
      }
      previous = index;
      r.samples.push_back(s);
    }
  }
  if (is_tf(type) && options.child_frame.empty())
    throw InputError(path + ": topic " + fields::shown_word(options.topic) + " (" + type +
                     ") needs --child-frame naming the ball's; its child frames are " + joined(children));
  if (is_tf(type) && children.count(options.child_frame) == 0) {
    bad.throw_if_bad();  // a damaged message may be why the frame is missing: say that first
    throw InputError(path + ": topic " + fields::shown_word(options.topic) + " has no transform with child frame '" +
                     options.child_frame + "'; its child frames are " + joined(children));
  }
  bad.throw_if_bad();
  if (r.samples.empty()) throw InputError(path + ": topic " + fields::shown_word(options.topic) + " gave no samples");
  return r;
}

Recording read_recording(const std::string& path, const RecordingFrame& frame, const Ros2Options& options) {
  fields::regular_file_size(path, "recording");  // a FIFO or a device is refused, not waited on or read
  char magic[sizeof kMcapMagic] = {};
  std::ifstream in(path, std::ios::binary);
  const bool has_magic = in.read(magic, sizeof magic) && std::memcmp(magic, kMcapMagic, sizeof magic) == 0;
  const bool mcap_name = path.size() >= 5 && path.compare(path.size() - 5, 5, ".mcap") == 0;
  if (has_magic || mcap_name) return read_recording_ros2(path, frame, options);
  const char* flag = !options.topic.empty()         ? "--topic"
                     : !options.child_frame.empty() ? "--child-frame"
                     : options.log_time             ? "--log-time"
                                                    : nullptr;
  if (flag != nullptr)
    throw InputError(path + ": " + flag + " applies to ROS 2 bags (MCAP), and this file is read as a CSV recording");
  return read_recording_csv(path, frame);
}

void write_recording_ros2(const std::string& path, const std::vector<RecordedSample>& samples,
                          const Ros2WriteOptions& o) {
  if (!supported(o.type))
    throw InputError(path + ": cannot write type '" + o.type + "': catchsim writes " + supported_list());
  if (o.topic.empty()) throw InputError(path + ": the topic must not be empty");
  // Every stamp checked before the file is created, so that a bad sample leaves no partial bag.
  std::vector<std::uint64_t> stamps(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const RecordedSample& s = samples[i];
    const double t = s.t + o.t_offset;
    const std::string which = path + ": sample " + std::to_string(i) + " (t = " + format_value(s.t) + " s): ";
    if (!(t >= 0.0 && t < 2147483648.0))
      throw InputError(which + "stamp " + format_value(t) + " s is outside builtin_interfaces/Time's 0 to 2^31 s");
    if (!s.p_W.allFinite()) throw InputError(which + "the position is not finite");
    stamps[i] = static_cast<std::uint64_t>(std::llround(t * 1e9));
    if (i > 0 && stamps[i] <= stamps[i - 1])
      throw InputError(which + "stamp " + std::to_string(stamps[i]) + " ns does not follow " +
                       std::to_string(stamps[i - 1]) + " ns: stamps must increase");
  }

  mcap::Writer::Options wo;
  wo.profile = "ros2";
  mcap::Writer w(path, wo);
  const std::uint16_t schema = w.add_schema(o.type, "ros2msg", cdr::ros2msg_definition(o.type));
  const std::uint16_t channel = w.add_channel(schema, o.topic, "cdr", {{"offered_qos_profiles", kQos}});
  for (std::size_t i = 0; i < samples.size(); ++i) {
    cdr::Header h;
    h.stamp.sec = static_cast<std::int32_t>(stamps[i] / 1000000000u);
    h.stamp.nanosec = static_cast<std::uint32_t>(stamps[i] % 1000000000u);
    h.frame_id = o.frame_id;
    const cdr::Point p{samples[i].p_W.x(), samples[i].p_W.y(), samples[i].p_W.z()};
    cdr::TransformStamped t;
    t.header = h;
    t.child_frame_id = o.child_frame;
    t.transform.translation = p;
    std::string data;
    if (o.type == cdr::kPointStamped) {
      data = cdr::encode(cdr::PointStamped{h, p});
    } else if (o.type == cdr::kPoseStamped) {
      cdr::PoseStamped m;
      m.header = h;
      m.pose.position = p;
      data = cdr::encode(m);
    } else if (o.type == cdr::kTransformStamped) {
      data = cdr::encode(t);
    } else {
      data = cdr::encode(cdr::TFMessage{{t}});
    }
    w.write(channel, stamps[i], stamps[i], data);
  }
  w.close();
}

}  // namespace catchsim
