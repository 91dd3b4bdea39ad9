#include "catchsim/sim/trial_io.hpp"

#include <nlohmann/json.hpp>

#include <cmath>

namespace catchsim {
namespace {

using nlohmann::json;

json vec3(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

/// Reads fields of one JSON object, naming the path in every error.
struct Obj {
  const json& j;
  std::string path;
  const std::string& where;

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw InputError(where + ": " + path + key + ": " + what);
  }
  const json& at(const std::string& key) const {
    if (!j.is_object()) throw InputError(where + ": " + path + ": must be an object");
    const auto it = j.find(key);
    if (it == j.end()) fail(key, "missing");
    return *it;
  }
  double num(const std::string& key) const {
    const json& v = at(key);
    if (!v.is_number()) fail(key, "must be a number, got " + v.dump());
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(key, "must be finite");
    return d;
  }
  bool boolean(const std::string& key) const {
    const json& v = at(key);
    if (!v.is_boolean()) fail(key, "must be true or false, got " + v.dump());
    return v.get<bool>();
  }
  std::string str(const std::string& key) const {
    const json& v = at(key);
    if (!v.is_string()) fail(key, "must be a string, got " + v.dump());
    return v.get<std::string>();
  }
  std::uint64_t u64(const std::string& key) const {
    const json& v = at(key);
    if (!v.is_number_unsigned()) fail(key, "must be a non-negative integer, got " + v.dump());
    return v.get<std::uint64_t>();
  }
  int integer(const std::string& key) const {
    const json& v = at(key);
    if (!v.is_number_integer()) fail(key, "must be an integer, got " + v.dump());
    return v.get<int>();
  }
  Eigen::Vector3d v3(const std::string& key) const {
    const json& v = at(key);
    if (!v.is_array() || v.size() != 3) fail(key, "must be an array of 3 numbers, got " + v.dump());
    Eigen::Vector3d out;
    for (int i = 0; i < 3; ++i) {
      const json& e = v[static_cast<std::size_t>(i)];
      if (!e.is_number() || !std::isfinite(e.get<double>())) fail(key, "must hold 3 finite numbers, got " + v.dump());
      out[i] = e.get<double>();
    }
    return out;
  }
  Obj sub(const std::string& key) const { return {at(key), path + key + ".", where}; }
};

}  // namespace

std::string trial_config_json(const TrialConfig& c) {
  const EstimatorParams& e = c.estimator;
  const BallParams& b = c.world.ball;
  const json j = {
      {"planner", c.planner},
      {"mocap",
       {{"rate_hz", c.mocap.rate_hz},
        {"noise_sigma", c.mocap.noise_sigma},
        {"latency", c.mocap.latency},
        {"dropout", c.mocap.dropout},
        {"bias", vec3(c.mocap.bias_W)}}},
      {"estimator",
       {{"model", to_string(e.model)},
        {"noise_sigma", e.noise_sigma},
        {"accel_sigma", e.accel_sigma},
        {"buffer_size", e.buffer_size},
        {"min_states", e.min_states},
        {"gravity", e.gravity},
        {"fit_accel_prior_sigma", e.fit_accel_prior_sigma},
        {"drag_prior_mean", e.drag_prior_mean},
        {"drag_prior_sigma", e.drag_prior_sigma},
        {"drag_accel_sigma", e.drag_accel_sigma},
        {"drag_fit_floor_z", e.drag_fit_floor_z},
        {"drag_fit_horizon", e.drag_fit_horizon}}},
      {"gains",
       {{"kp_arm", c.gains.kp_arm}, {"kd_arm", c.gains.kd_arm}, {"kp_base", c.gains.kp_base}, {"kd_base", c.gains.kd_base}}},
      {"world",
       {{"dt", c.world.dt},
        {"ball",
         {{"radius", b.radius},
          {"mass", b.mass},
          {"restitution", b.restitution},
          {"friction", b.friction},
          {"drag", b.drag},
          {"drag_coefficient", b.drag_coefficient},
          {"air_density", b.air_density}}},
        {"floor_restitution", c.world.floor_restitution},
        {"floor_friction", c.world.floor_friction},
        {"robot_restitution", c.world.robot_restitution},
        {"robot_friction", c.world.robot_friction},
        {"cup_restitution", c.world.cup_restitution},
        {"cup_friction", c.world.cup_friction},
        {"cup_link", c.world.cup_link}}},
      {"cup", {{"inner_radius", c.cup.inner_radius}, {"bottom", c.cup.bottom}, {"rim", c.cup.rim}}},
      {"plan_latency", c.plan_latency},
      {"max_time", c.max_time},
      {"hold_time", c.hold_time},
      {"seed", c.seed},
      {"index", c.index},
      {"oracle", c.oracle}};
  return j.dump();
}

TrialConfig trial_config_from_json(const std::string& text, const std::string& where) {
  const json root = json::parse(text, nullptr, false);
  if (root.is_discarded()) throw InputError(where + ": the configuration is not valid JSON");
  const Obj top{root, "", where};
  TrialConfig c;
  c.planner = top.str("planner");
  const Obj m = top.sub("mocap");
  c.mocap.rate_hz = m.num("rate_hz");
  c.mocap.noise_sigma = m.num("noise_sigma");
  c.mocap.latency = m.num("latency");
  c.mocap.dropout = m.num("dropout");
  c.mocap.bias_W = m.v3("bias");
  const Obj e = top.sub("estimator");
  try {
    c.estimator.model = parse_ball_model(e.str("model"));
  } catch (const InputError& err) {
    throw InputError(where + ": estimator.model: " + err.what());
  }
  c.estimator.noise_sigma = e.num("noise_sigma");
  c.estimator.accel_sigma = e.num("accel_sigma");
  c.estimator.buffer_size = e.integer("buffer_size");
  c.estimator.min_states = e.integer("min_states");
  c.estimator.gravity = e.num("gravity");
  c.estimator.fit_accel_prior_sigma = e.num("fit_accel_prior_sigma");
  c.estimator.drag_prior_mean = e.num("drag_prior_mean");
  c.estimator.drag_prior_sigma = e.num("drag_prior_sigma");
  c.estimator.drag_accel_sigma = e.num("drag_accel_sigma");
  c.estimator.drag_fit_floor_z = e.num("drag_fit_floor_z");
  c.estimator.drag_fit_horizon = e.num("drag_fit_horizon");
  const Obj g = top.sub("gains");
  c.gains.kp_arm = g.num("kp_arm");
  c.gains.kd_arm = g.num("kd_arm");
  c.gains.kp_base = g.num("kp_base");
  c.gains.kd_base = g.num("kd_base");
  const Obj w = top.sub("world");
  c.world.dt = w.num("dt");
  const Obj b = w.sub("ball");
  c.world.ball.radius = b.num("radius");
  c.world.ball.mass = b.num("mass");
  c.world.ball.restitution = b.num("restitution");
  c.world.ball.friction = b.num("friction");
  c.world.ball.drag = b.boolean("drag");
  c.world.ball.drag_coefficient = b.num("drag_coefficient");
  c.world.ball.air_density = b.num("air_density");
  c.world.floor_restitution = w.num("floor_restitution");
  c.world.floor_friction = w.num("floor_friction");
  c.world.robot_restitution = w.num("robot_restitution");
  c.world.robot_friction = w.num("robot_friction");
  c.world.cup_restitution = w.num("cup_restitution");
  c.world.cup_friction = w.num("cup_friction");
  c.world.cup_link = w.str("cup_link");
  const Obj cup = top.sub("cup");
  c.cup.inner_radius = cup.num("inner_radius");
  c.cup.bottom = cup.num("bottom");
  c.cup.rim = cup.num("rim");
  c.plan_latency = top.num("plan_latency");
  c.max_time = top.num("max_time");
  c.hold_time = top.num("hold_time");
  c.seed = top.u64("seed");
  c.index = top.u64("index");
  c.oracle = top.boolean("oracle");
  try {
    c.validate();
  } catch (const InputError& err) {
    throw InputError(where + ": " + err.what());
  }
  return c;
}

std::string throw_json(const Throw& t) { return json{{"p", vec3(t.p)}, {"v", vec3(t.v)}}.dump(); }

Throw throw_from_json(const std::string& text, const std::string& where) {
  const json root = json::parse(text, nullptr, false);
  if (root.is_discarded()) throw InputError(where + ": the throw is not valid JSON");
  const Obj top{root, "throw.", where};
  return {top.v3("p"), top.v3("v")};
}

}  // namespace catchsim
