#include "catchsim/replays/replay.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>
#include <stdexcept>

#include "foxglove_schemas.hpp"

namespace catchsim::replay {
namespace {

struct TopicInfo {
  const char* topic;
  const char* schema;  ///< the schema's name; Foxglove keys its 3D panel on the foxglove.* names
};

constexpr TopicInfo kTopics[] = {
    {"/catchsim/ball", "catchsim.Ball"},
    {"/catchsim/observation", "catchsim.Observation"},
    {"/catchsim/estimate", "catchsim.Estimate"},
    {"/catchsim/plan", "catchsim.Plan"},
    {"/catchsim/joints", "catchsim.Joints"},
    {"/catchsim/outcome", "catchsim.Outcome"},
    {"/catchsim/contacts", "catchsim.Contact"},
    {"/tf", "foxglove.FrameTransforms"},
    {"/scene", "foxglove.SceneUpdate"},
    {"/robot", "foxglove.SceneUpdate"},
};
static_assert(sizeof(kTopics) / sizeof(kTopics[0]) == kJsonTopics);

const char* schema_text(std::size_t i, const ChannelSchemas& own) {
  if (i < kOwnTopics) return own[i].c_str();
  return static_cast<Topic>(i) == Topic::FrameTransforms ? kFrameTransformsSchema : kSceneUpdateSchema;
}
constexpr const char* kStateTopic = "/catchsim/state";
constexpr const char* kStateEncoding = "catchsim.f64le";

std::string layout() {
  std::string s;
  for (int i = 0; i < kStateDoubles; ++i) s += (i ? "," : "") + state_field(i);
  return s;
}

}  // namespace

const StateBlock& state_block(std::string_view name) {
  for (const StateBlock& b : kStateLayout)
    if (name == b.name) return b;
  throw std::logic_error("replay state: no block named '" + std::string(name) + "'");
}

std::string state_field(int i) {
  for (const StateBlock& b : kStateLayout)
    if (i >= b.offset && i < b.offset + b.width)
      return b.width == 1 ? std::string(b.name) : std::string(b.name) + "[" + std::to_string(i - b.offset) + "]";
  throw std::logic_error("replay state: no field at " + std::to_string(i));
}

const char* topic_name(Topic topic) { return kTopics[static_cast<int>(topic)].topic; }

std::uint64_t to_ns(double t) { return t <= 0.0 ? 0 : static_cast<std::uint64_t>(std::llround(t * 1e9)); }

Writer::Writer(const std::string& path, const Header& h, const std::string& urdf, const std::string& robot_json,
               const ChannelSchemas& schemas)
    : mcap_(path, [] {
        mcap::Writer::Options o;
        o.profile = kProfile;
        o.library = "catchsim";
        return o;
      }()) {
  mcap::KeyValues values{{"format_version", std::to_string(h.format_version)},
                         {"catchsim_version", h.catchsim_version},
                         {"fingerprint", h.fingerprint},
                         {"config", h.config_json},
                         {"throw", h.throw_json},
                         {"planner", h.planner},
                         {"seed", std::to_string(h.seed)},
                         {"index", std::to_string(h.index)}};
  if (!h.recorded_json.empty()) values["recorded"] = h.recorded_json;
  mcap_.add_metadata({kHeaderName, values});
  mcap_.add_attachment({0, 0, "robot.urdf", "application/xml", urdf});
  mcap_.add_attachment({0, 0, "robot.json", "application/json", robot_json});
  state_channel_ = mcap_.add_channel(0, kStateTopic, kStateEncoding, {{"layout", layout()}});
  std::uint16_t scene_schema = 0;
  for (std::size_t i = 0; i < json_channels_.size(); ++i) {
    // /scene and /robot share one schema record.
    const bool robot = static_cast<Topic>(i) == Topic::Robot;
    const std::uint16_t schema =
        robot ? scene_schema : mcap_.add_schema(kTopics[i].schema, "jsonschema", schema_text(i, schemas));
    if (static_cast<Topic>(i) == Topic::SceneUpdate) scene_schema = schema;
    json_channels_[i] = mcap_.add_channel(schema, kTopics[i].topic, "json");
  }
}

void Writer::state(const State& s) {
  std::string bytes(kStateDoubles * 8, '\0');
  for (int i = 0; i < kStateDoubles; ++i) {
    std::uint64_t u;
    std::memcpy(&u, &s[static_cast<std::size_t>(i)], 8);
    for (int b = 0; b < 8; ++b) bytes[static_cast<std::size_t>(8 * i + b)] = static_cast<char>((u >> (8 * b)) & 0xff);
  }
  const std::uint64_t t = to_ns(s[0]);
  mcap_.write(state_channel_, t, t, bytes);
}

void Writer::json(Topic topic, double t, const std::string& payload) {
  const std::uint64_t ns = to_ns(t);
  mcap_.write(json_channels_[static_cast<std::size_t>(topic)], ns, ns, payload);
}

void Writer::camera(std::size_t camera, CameraTopic topic, double t, const std::string& payload) {
  if (camera_channels_.size() <= camera) camera_channels_.resize(camera + 1, {-1, -1, -1, -1});
  int& channel = camera_channels_[camera][static_cast<std::size_t>(topic)];
  if (channel < 0) {
    static constexpr const char* kNames[] = {"image", "depth", "calibration", "detections"};
    const std::size_t kind = topic == CameraTopic::Calibration ? 1 : topic == CameraTopic::Detections ? 2 : 0;
    static constexpr const char* kSchemaNames[] = {"foxglove.RawImage", "foxglove.CameraCalibration",
                                                   "foxglove.ImageAnnotations"};
    const char* texts[] = {kRawImageSchema, kCameraCalibrationSchema, kImageAnnotationsSchema};
    if (camera_schemas_[kind] == 0) camera_schemas_[kind] = mcap_.add_schema(kSchemaNames[kind], "jsonschema", texts[kind]);
    channel = mcap_.add_channel(camera_schemas_[kind],
                                "/camera" + std::to_string(camera) + "/" + kNames[static_cast<std::size_t>(topic)], "json");
  }
  const std::uint64_t ns = to_ns(t);
  mcap_.write(static_cast<std::uint16_t>(channel), ns, ns, payload);
}

void Writer::close() { mcap_.close(); }

Replay read(const std::string& path, const mcap::ReadOptions& options) {
  return parse(mcap::read_file(path, options), path);
}

namespace {

/// The header record's fields and the robot's attachments into r; the format version.
std::uint64_t read_header(const mcap::File& f, const std::string& path, Replay& r) {
  const mcap::Metadata* header = nullptr;
  for (const mcap::Metadata& m : f.metadata)
    if (m.name == kHeaderName) header = &m;
  if (header == nullptr) throw InputError(path + ": no '" + std::string(kHeaderName) + "' metadata record");
  auto field = [&](const char* key) -> const std::string& {
    const auto it = header->values.find(key);
    if (it == header->values.end())
      throw InputError(path + ": " + kHeaderName + ": missing field '" + key + "'");
    return it->second;
  };
  auto integer = [&](const char* key) {
    const std::string& s = field(key);
    char* end = nullptr;
    errno = 0;
    const unsigned long long v = std::strtoull(s.c_str(), &end, 10);
    if (s.empty() || end != s.c_str() + s.size() || errno != 0)
      throw InputError(path + ": " + kHeaderName + ": field '" + key + "' is not an integer: '" + s + "'");
    return static_cast<std::uint64_t>(v);
  };
  const std::uint64_t version = integer("format_version");
  if (version < static_cast<std::uint64_t>(kOldestFormatVersion) || version > static_cast<std::uint64_t>(kFormatVersion))
    throw InputError(path + ": " + kHeaderName + ": unknown format_version " + std::to_string(version) +
                     " (this catchsim reads " + std::to_string(kOldestFormatVersion) + " to " +
                     std::to_string(kFormatVersion) + ")");
  r.header.format_version = static_cast<int>(version);
  r.header.catchsim_version = field("catchsim_version");
  r.header.fingerprint = field("fingerprint");
  r.header.config_json = field("config");
  r.header.throw_json = field("throw");
  if (const auto it = header->values.find("recorded"); it != header->values.end()) {
    if (it->second.empty()) throw InputError(path + ": " + kHeaderName + ": field 'recorded' is empty");
    r.header.recorded_json = it->second;
  }
  r.header.planner = field("planner");
  r.header.seed = integer("seed");
  r.header.index = integer("index");
  for (const mcap::Attachment& a : f.attachments) {
    if (a.name == "robot.urdf") r.urdf = a.data;
    if (a.name == "robot.json") r.robot_json = a.data;
  }
  if (r.urdf.empty()) throw InputError(path + ": no 'robot.urdf' attachment");
  if (r.robot_json.empty()) throw InputError(path + ": no 'robot.json' attachment");
  return version;
}

/// One state message: kStateDoubles little-endian doubles.
State decode_state(const std::string& data) {
  State s;
  for (int i = 0; i < kStateDoubles; ++i) {
    std::uint64_t u = 0;
    for (int b = 0; b < 8; ++b)
      u |= static_cast<std::uint64_t>(static_cast<unsigned char>(data[static_cast<std::size_t>(8 * i + b)]))
           << (8 * b);
    std::memcpy(&s[static_cast<std::size_t>(i)], &u, 8);
  }
  return s;
}

/// The state must be finite, except at the very end of a trial that ended in a numerical failure.
void check_states_finite(const Replay& r, const std::string& path) {
  const bool numerical_failure =
      !r.of(Topic::Outcome).empty() && r.of(Topic::Outcome)[0].second.find("numerical_failure") != std::string::npos;
  for (std::size_t k = 0; k < r.states.size(); ++k) {
    if (numerical_failure && k + 1 == r.states.size()) break;
    for (int i = 0; i < kStateDoubles; ++i)
      if (!std::isfinite(r.states[k][static_cast<std::size_t>(i)]))
        throw InputError(path + ": " + kStateTopic + " sample " + std::to_string(k) + " (t = " +
                         std::to_string(r.states[k][0]) + " s): field " + state_field(i) + " is " +
                         (std::isnan(r.states[k][static_cast<std::size_t>(i)]) ? "NaN" : "infinite") +
                         " where a number must be finite");
  }
}

}  // namespace

Replay parse(mcap::File file, const std::string& path) {
  Replay r;
  r.path = path;
  r.file = std::move(file);
  const mcap::File& f = r.file;
  r.complete = f.complete;
  r.salvage_note = f.salvage_note;
  if (f.profile != kProfile)
    throw mcap::FormatError(path, 8, "Header record: profile '" + f.profile + "' is not a catchsim replay ('" +
                                         kProfile + "')");
  const std::uint64_t version = read_header(f, path, r);

  const mcap::Channel* state = f.channel(kStateTopic);
  if (state == nullptr) throw InputError(path + ": missing channel " + kStateTopic);
  if (state->message_encoding != kStateEncoding || state->metadata.count("layout") == 0 ||
      state->metadata.at("layout") != layout())
    throw InputError(path + ": channel " + kStateTopic + ": unknown encoding or layout");
  std::map<std::uint16_t, int> json_topic;
  for (std::size_t i = 0; i < kJsonTopics; ++i) {
    const mcap::Channel* c = f.channel(kTopics[i].topic);
    if (c == nullptr) {
      // The outcome is written last: a salvaged file may lack it. Version 1 had no /robot,
      // version 2 no /catchsim/contacts.
      if (static_cast<Topic>(i) == Topic::Outcome && !f.complete) continue;
      if (static_cast<Topic>(i) == Topic::Robot && version < 2) continue;
      if (static_cast<Topic>(i) == Topic::Contacts && version < 3) continue;
      throw InputError(path + ": missing channel " + kTopics[i].topic);
    }
    json_topic[c->id] = static_cast<int>(i);
  }
  std::size_t n = 0;
  for (const mcap::Message& m : f.messages) {
    ++n;
    if (m.channel_id == state->id) {
      if (m.data.size() != kStateDoubles * 8)
        throw InputError(path + ": message " + std::to_string(n) + " on " + kStateTopic + ": " +
                         std::to_string(m.data.size()) + " bytes, expected " + std::to_string(kStateDoubles * 8));
      r.states.push_back(decode_state(m.data));
    } else if (const auto it = json_topic.find(m.channel_id); it != json_topic.end()) {
      r.messages[static_cast<std::size_t>(it->second)].push_back({static_cast<double>(m.log_time) * 1e-9, m.data});
    }
  }
  if (r.states.empty()) throw InputError(path + ": channel " + std::string(kStateTopic) + " has no messages");
  if (f.complete && r.of(Topic::Outcome).size() != 1)
    throw InputError(path + ": channel /catchsim/outcome must hold exactly one message, holds " +
                     std::to_string(r.of(Topic::Outcome).size()));
  check_states_finite(r, path);
  return r;
}

}  // namespace catchsim::replay
