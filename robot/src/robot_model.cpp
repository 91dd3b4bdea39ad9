#include "catchsim/robot/robot_model.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <initializer_list>
#include <sstream>

namespace catchsim {
namespace {

using nlohmann::json;

constexpr double kDegToRad = kPi / 180.0;

/// Reads fields of one JSON object, naming the file and the field path in every error.
class Fields {
 public:
  Fields(const json& obj, std::string file, std::string path)
      : obj_(obj), file_(std::move(file)), path_(std::move(path)) {
    if (!obj_.is_object()) fail(path_, "must be an object");
  }

  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw InputError(file_ + ": " + field + ": " + what);
  }

  std::string name(const char* key) const { return path_.empty() ? key : path_ + "." + key; }

  const json& get(const char* key) const {
    auto it = obj_.find(key);
    if (it == obj_.end()) fail(name(key), "missing");
    return *it;
  }

  double number(const char* key) const {
    const json& v = get(key);
    if (!v.is_number()) fail(name(key), "must be a number, got " + v.dump());
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(name(key), "must be finite, got " + format_value(d));
    return d;
  }

  double positive(const char* key) const {
    const double d = number(key);
    if (!(d > 0.0)) fail(name(key), "must be > 0, got " + format_value(d));
    return d;
  }

  std::string string(const char* key) const {
    const json& v = get(key);
    if (!v.is_string()) fail(name(key), "must be a string, got " + v.dump());
    return v.get<std::string>();
  }

  std::vector<double> numbers(const char* key, std::size_t count) const {
    const json& v = get(key);
    if (!v.is_array() || v.size() != count)
      fail(name(key), "must be an array of " + std::to_string(count) + " numbers, got " + v.dump());
    std::vector<double> out;
    for (std::size_t i = 0; i < count; ++i) {
      const std::string field = name(key) + "[" + std::to_string(i) + "]";
      if (!v[i].is_number()) fail(field, "must be a number, got " + v[i].dump());
      const double d = v[i].get<double>();
      if (!std::isfinite(d)) fail(field, "must be finite, got " + format_value(d));
      out.push_back(d);
    }
    return out;
  }

  /// Unknown keys are errors: a misspelt limit must not silently fall back to a default.
  void only(std::initializer_list<const char*> keys) const {
    for (auto it = obj_.begin(); it != obj_.end(); ++it) {
      bool known = false;
      for (const char* k : keys) known = known || it.key() == k;
      if (!known) fail(name(it.key().c_str()), "unknown field");
    }
  }

 private:
  const json& obj_;
  std::string file_;
  std::string path_;
};

JointInfo read_joint(const json& j, const std::string& file, std::size_t index) {
  Fields f(j, file, "joints[" + std::to_string(index) + "]");
  JointInfo info;
  info.name = f.string("name");
  const std::string type = f.string("type");
  if (type == "revolute") {
    f.only({"name", "type", "q_min_deg", "q_max_deg", "qd_max_deg", "qdd_max_deg"});
    info.type = JointType::Revolute;
    info.limits = {f.number("q_min_deg") * kDegToRad, f.number("q_max_deg") * kDegToRad,
                   f.positive("qd_max_deg") * kDegToRad, f.positive("qdd_max_deg") * kDegToRad};
  } else if (type == "prismatic") {
    f.only({"name", "type", "q_min", "q_max", "qd_max", "qdd_max"});
    info.type = JointType::Prismatic;
    info.limits = {f.number("q_min"), f.number("q_max"), f.positive("qd_max"),
                   f.positive("qdd_max")};
  } else {
    f.fail(f.name("type"), "must be \"revolute\" or \"prismatic\", got \"" + type + "\"");
  }
  return info;
}

}  // namespace

void validate_robot_model(const RobotModel& m) {
  const std::string& file = m.source.empty() ? std::string("<robot model>") : m.source;
  auto fail = [&](const std::string& field, const std::string& what) {
    throw InputError(file + ": " + field + ": " + what);
  };
  auto finite = [&](const std::string& field, double v) {
    if (!std::isfinite(v)) fail(field, "must be finite, got " + format_value(v));
  };
  const double dh[] = {m.dh.d1, m.dh.a2, m.dh.a3, m.dh.d4, m.dh.d5, m.dh.d6};
  const char* dh_names[] = {"d1", "a2", "a3", "d4", "d5", "d6"};
  for (int i = 0; i < 6; ++i) finite(std::string("ur10_dh.") + dh_names[i], dh[i]);
  if (m.dh.a2 == 0.0) fail("ur10_dh.a2", "must be non-zero, got 0");
  if (m.dh.a3 == 0.0) fail("ur10_dh.a3", "must be non-zero, got 0");
  if (!(m.dh.d4 > 0.0)) fail("ur10_dh.d4", "must be > 0, got " + format_value(m.dh.d4));
  for (int i = 0; i < 3; ++i) finite("arm_mount.xyz[" + std::to_string(i) + "]", m.p_BA[i]);
  finite("arm_mount.yaw_deg", m.yaw_BA);
  if (!(m.tool_offset >= 0.0) || !std::isfinite(m.tool_offset))
    fail("tool_offset", "must be finite and >= 0, got " + format_value(m.tool_offset));
  if (!(m.catch_space.radius > 0.0) || !std::isfinite(m.catch_space.radius))
    fail("catch_space.radius", "must be finite and > 0, got " + format_value(m.catch_space.radius));
  if (!(m.catch_space.height > 0.0) || !std::isfinite(m.catch_space.height))
    fail("catch_space.height", "must be finite and > 0, got " + format_value(m.catch_space.height));

  for (int i = 0; i < kDof; ++i) {
    const JointInfo& j = m.joints[static_cast<std::size_t>(i)];
    const std::string p = "joints[" + std::to_string(i) + "]";
    const JointType expected = i < kArmDof ? JointType::Revolute : JointType::Prismatic;
    if (j.type != expected)
      fail(p + ".type", std::string("joint ") + std::to_string(i) + " must be " +
                            (i < kArmDof ? "revolute (UR10 joints come first)"
                                         : "prismatic (base x, then base y)"));
    finite(p + ".q_min", j.limits.q_min);
    finite(p + ".q_max", j.limits.q_max);
    if (!(j.limits.q_min < j.limits.q_max))
      fail(p, "q_min must be < q_max, got " + format_value(j.limits.q_min) + " >= " +
                  format_value(j.limits.q_max));
    if (!(j.limits.qd_max > 0.0) || !std::isfinite(j.limits.qd_max))
      fail(p + ".qd_max", "must be finite and > 0, got " + format_value(j.limits.qd_max));
    if (!(j.limits.qdd_max > 0.0) || !std::isfinite(j.limits.qdd_max))
      fail(p + ".qdd_max", "must be finite and > 0, got " + format_value(j.limits.qdd_max));
    const double q = m.q_start[i];
    if (!std::isfinite(q) || q < j.limits.q_min || q > j.limits.q_max)
      fail("start", "joint " + j.name + " start " + format_value(q) + " is outside [" +
                        format_value(j.limits.q_min) + ", " + format_value(j.limits.q_max) + "]");
  }
  const JointLimits& l6 = m.limits(5);
  if (!std::isfinite(m.q6_fixed) || m.q6_fixed < l6.q_min || m.q6_fixed > l6.q_max)
    fail("q6_fixed_deg", "must lie within joint 6's limits, got " + format_value(m.q6_fixed) + " rad");
}

RobotModel load_robot_model(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open robot description");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_robot_model(ss.str(), path);
}

RobotModel parse_robot_model(const std::string& text, const std::string& path) {
  json root;
  try {
    root = json::parse(text);
  } catch (const json::parse_error& e) {
    throw InputError(path + ": malformed JSON at byte " + std::to_string(e.byte) + ": " + e.what());
  } catch (const json::exception& e) {
    // For example a number beyond double range such as 1e999.
    throw InputError(path + ": unreadable JSON: " + e.what());
  }
  Fields top(root, path, "");
  top.only({"name", "ur10_dh", "arm_mount", "tool_offset", "q6_fixed_deg", "catch_space", "joints",
            "start"});
  RobotModel m;
  m.source = path;
  m.text = text;
  m.name = top.string("name");

  Fields dh(top.get("ur10_dh"), path, "ur10_dh");
  dh.only({"d1", "a2", "a3", "d4", "d5", "d6"});
  m.dh = {dh.number("d1"), dh.number("a2"), dh.number("a3"),
          dh.number("d4"), dh.number("d5"), dh.number("d6")};

  Fields mount(top.get("arm_mount"), path, "arm_mount");
  mount.only({"xyz", "yaw_deg"});
  const auto xyz = mount.numbers("xyz", 3);
  m.p_BA = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
  m.yaw_BA = mount.number("yaw_deg") * kDegToRad;

  m.tool_offset = top.number("tool_offset");
  m.q6_fixed = top.number("q6_fixed_deg") * kDegToRad;

  Fields space(top.get("catch_space"), path, "catch_space");
  space.only({"radius", "height"});
  m.catch_space = {space.number("radius"), space.number("height")};

  const json& joints = top.get("joints");
  if (!joints.is_array() || joints.size() != static_cast<std::size_t>(kDof))
    top.fail("joints", "must be an array of " + std::to_string(kDof) + " joints, got " +
                           std::to_string(joints.is_array() ? joints.size() : 0) + " entries");
  for (std::size_t i = 0; i < joints.size(); ++i) m.joints[i] = read_joint(joints[i], path, i);

  Fields start(top.get("start"), path, "start");
  start.only({"arm_deg", "base"});
  const auto arm = start.numbers("arm_deg", kArmDof);
  const auto base = start.numbers("base", 2);
  for (int i = 0; i < kArmDof; ++i) m.q_start[i] = arm[static_cast<std::size_t>(i)] * kDegToRad;
  m.q_start[kBaseX] = base[0];
  m.q_start[kBaseY] = base[1];

  validate_robot_model(m);
  return m;
}

}  // namespace catchsim
