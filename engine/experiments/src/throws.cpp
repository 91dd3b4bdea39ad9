#include "catchsim/experiments/throws.hpp"

#include "catchsim/experiments/random.hpp"
#include "catchsim/planners/ball.hpp"
#include "catchsim/robot/kinematics.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <ostream>

namespace catchsim {
namespace {

using nlohmann::json;

struct Reader {
  const std::string& file;
  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw InputError(file + ": " + field + ": " + what);
  }
  const json& get(const json& obj, const std::string& path, const char* key) const {
    if (!obj.is_object()) fail(path, "must be an object");
    const auto it = obj.find(key);
    if (it == obj.end()) fail(path.empty() ? key : path + "." + key, "missing");
    return *it;
  }
  void only(const json& obj, const std::string& path, std::initializer_list<const char*> keys) const {
    for (auto it = obj.begin(); it != obj.end(); ++it) {
      bool known = false;
      for (const char* k : keys) known = known || it.key() == k;
      if (!known) fail(path.empty() ? it.key() : path + "." + it.key(), "unknown field");
    }
  }
  double number(const json& obj, const std::string& path, const char* key) const {
    const json& v = get(obj, path, key);
    const std::string name = path + "." + key;
    if (!v.is_number()) fail(name, "must be a number, got " + v.dump());
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(name, "must be finite, got " + format_value(d));
    return d;
  }
  Eigen::Vector3d vec3(const json& obj, const std::string& path, const char* key) const {
    const json& v = get(obj, path, key);
    const std::string name = path + "." + key;
    if (!v.is_array() || v.size() != 3) fail(name, "must be an array of 3 numbers, got " + v.dump());
    Eigen::Vector3d out;
    for (int i = 0; i < 3; ++i) {
      if (!v[static_cast<std::size_t>(i)].is_number())
        fail(name + "[" + std::to_string(i) + "]", "must be a number, got " + v[static_cast<std::size_t>(i)].dump());
      out[i] = v[static_cast<std::size_t>(i)].get<double>();
      if (!std::isfinite(out[i])) fail(name + "[" + std::to_string(i) + "]", "must be finite");
    }
    return out;
  }
  Gaussian3 gaussian(const json& obj, const char* key) const {
    const json& g = get(obj, "", key);
    only(g, key, {"mean", "sigma"});
    Gaussian3 out{vec3(g, key, "mean"), vec3(g, key, "sigma")};
    for (int i = 0; i < 3; ++i)
      if (out.sigma[i] < 0.0)
        fail(std::string(key) + ".sigma[" + std::to_string(i) + "]", "must be >= 0, got " + format_value(out.sigma[i]));
    return out;
  }
};

}  // namespace

Throw nominal_throw(const RobotModel& model) {
  const EndEffector ee = forward_kinematics(model, model.q_start);
  Throw t;
  t.p = Eigen::Vector3d(2.8, 2.8, 1.5);
  const double T = 1.0;
  t.v.head<2>() = (ee.p_WE.head<2>() - t.p.head<2>()) / T;
  t.v.z() = (ee.p_WE.z() - t.p.z() + 0.5 * kGravity * T * T) / T;
  return t;
}

ThrowDistribution load_throw_distribution(const std::string& path, const RobotModel& model) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open throw distribution");
  json root;
  try {
    root = json::parse(in);
  } catch (const json::exception& e) {
    throw InputError(path + ": malformed JSON: " + e.what());
  }
  const Reader r{path};
  if (!root.is_object()) r.fail("(top level)", "must be an object");
  ThrowDistribution d;
  d.source = path;
  const json& name = r.get(root, "", "name");
  if (!name.is_string() || name.get<std::string>().empty()) r.fail("name", "must be a non-empty string");
  d.name = name.get<std::string>();
  if (root.contains("description")) {
    if (!root["description"].is_string()) r.fail("description", "must be a string");
    d.description = root["description"].get<std::string>();
  }
  std::string kind = "thrower";
  if (root.contains("kind")) {
    if (!root["kind"].is_string()) r.fail("kind", "must be \"thrower\" or \"sphere_arrival\", got " + root["kind"].dump());
    kind = root["kind"].get<std::string>();
  }
  if (kind == "sphere_arrival") {
    d.kind = ThrowDistribution::Kind::SphereArrival;
    r.only(root, "", {"name", "description", "kind", "arrival_time", "sphere_radius", "height",
                      "horizontal_speed", "azimuth_spread_deg"});
    SphereArrival& a = d.sphere;
    a.arrival_time = r.number(root, "", "arrival_time");
    a.sphere_radius = r.number(root, "", "sphere_radius");
    a.azimuth_spread_deg = r.number(root, "", "azimuth_spread_deg");
    auto range = [&](const char* key, double& lo, double& hi) {
      const json& g = r.get(root, "", key);
      r.only(g, key, {"min", "max"});
      lo = r.number(g, key, "min");
      hi = r.number(g, key, "max");
      if (!(lo <= hi)) r.fail(key, "min must be <= max, got " + format_value(lo) + " > " + format_value(hi));
    };
    range("height", a.height_min, a.height_max);
    range("horizontal_speed", a.speed_min, a.speed_max);
    if (!(a.arrival_time > 0.0)) r.fail("arrival_time", "must be > 0, got " + format_value(a.arrival_time));
    if (a.sphere_radius < 0.0) r.fail("sphere_radius", "must be >= 0, got " + format_value(a.sphere_radius));
    if (!(a.height_min > 0.0)) r.fail("height.min", "must be > 0, got " + format_value(a.height_min));
    if (!(a.speed_min > 0.0)) r.fail("horizontal_speed.min", "must be > 0, got " + format_value(a.speed_min));
    if (a.azimuth_spread_deg < 0.0 || a.azimuth_spread_deg > 180.0)
      r.fail("azimuth_spread_deg", "must be in [0, 180], got " + format_value(a.azimuth_spread_deg));
    const EndEffector ee = forward_kinematics(model, model.q_start);
    d.sphere_center_W = ee.p_WE;
    d.approach_azimuth = std::atan2(ee.n_W.y(), ee.n_W.x());
    return d;
  }
  if (kind != "thrower") r.fail("kind", "must be \"thrower\" or \"sphere_arrival\", got \"" + kind + "\"");
  r.only(root, "", {"name", "description", "kind", "release", "aim", "flight_time"});
  d.release = r.gaussian(root, "release");
  d.aim = r.gaussian(root, "aim");
  const json& f = r.get(root, "", "flight_time");
  r.only(f, "flight_time", {"mean", "sigma", "min", "max"});
  d.flight_mean = r.number(f, "flight_time", "mean");
  d.flight_sigma = r.number(f, "flight_time", "sigma");
  d.flight_min = r.number(f, "flight_time", "min");
  d.flight_max = r.number(f, "flight_time", "max");
  if (d.flight_sigma < 0.0) r.fail("flight_time.sigma", "must be >= 0, got " + format_value(d.flight_sigma));
  if (!(d.flight_min > 0.0)) r.fail("flight_time.min", "must be > 0, got " + format_value(d.flight_min));
  if (!(d.flight_min <= d.flight_max))
    r.fail("flight_time", "min must be <= max, got " + format_value(d.flight_min) + " > " + format_value(d.flight_max));
  if (d.release.mean.z() <= 0.0) r.fail("release.mean[2]", "release height must be > 0, got " + format_value(d.release.mean.z()));
  return d;
}

ThrowDistribution find_throw_distribution(const std::string& assets_dir, const std::string& name_or_path,
                                          const RobotModel& model) {
  const std::filesystem::path named = std::filesystem::path(assets_dir) / "throws" / (name_or_path + ".json");
  std::error_code ec;
  if (name_or_path.find('/') == std::string::npos && std::filesystem::is_regular_file(named, ec))
    return load_throw_distribution(named.string(), model);
  if (std::filesystem::is_regular_file(name_or_path, ec)) return load_throw_distribution(name_or_path, model);
  throw InputError("unknown throw distribution '" + name_or_path + "' (neither " + named.string() +
                   " nor a file of that name)");
}

namespace {

ResolvedThrow resolve_sphere_arrival(const ThrowDistribution& d, std::uint64_t seed, std::uint64_t index) {
  // Stream 0: the draws bench-planners has always used for Table I.
  Rng rng(seed, index, /*stream*/ 0);
  const SphereArrival& p = d.sphere;
  Eigen::Vector3d u;
  do {
    u = Eigen::Vector3d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
  } while (u.squaredNorm() > 1.0);
  const Eigen::Vector3d c = d.sphere_center_W + p.sphere_radius * u;
  const double az = d.approach_azimuth + rng.uniform(-p.azimuth_spread_deg, p.azimuth_spread_deg) * (kPi / 180.0);
  const double speed = rng.uniform(p.speed_min, p.speed_max);
  const double height = rng.uniform(p.height_min, p.height_max);
  // Horizontal flight towards the robot at constant speed; the vertical velocity at t = 0 is
  // whatever makes the parabola pass through the arrival point at arrival_time.
  const double T = p.arrival_time;
  ResolvedThrow t;
  const Eigen::Vector2d toward_robot(-std::cos(az), -std::sin(az));
  t.release.v.head<2>() = speed * toward_robot;
  t.release.v.z() = (c.z() - height + 0.5 * kGravity * T * T) / T;
  t.release.p.head<2>() = c.head<2>() - t.release.v.head<2>() * T;
  t.release.p.z() = height;
  t.aim = c;
  t.flight_time = T;
  return t;
}

}  // namespace

std::string describe(const ThrowDistribution& d) {
  char buf[320];
  if (d.kind == ThrowDistribution::Kind::SphereArrival) {
    const SphereArrival& p = d.sphere;
    std::snprintf(buf, sizeof buf,
                  "reach a %.2f m sphere around the start catch point after %.2f s; height at t=0 %.1f-%.1f m, "
                  "horizontal speed %.1f-%.1f m/s, from the start normal's azimuth +-%.0f deg",
                  p.sphere_radius, p.arrival_time, p.height_min, p.height_max, p.speed_min, p.speed_max,
                  p.azimuth_spread_deg);
  } else {
    std::snprintf(buf, sizeof buf,
                  "released around (%.2f, %.2f, %.2f) m, aimed at (%.2f, %.2f, %.2f) m, flight %.2f +- %.2f s",
                  d.release.mean.x(), d.release.mean.y(), d.release.mean.z(), d.aim.mean.x(), d.aim.mean.y(),
                  d.aim.mean.z(), d.flight_mean, d.flight_sigma);
  }
  return buf;
}

ResolvedThrow resolve_throw(const ThrowDistribution& d, std::uint64_t seed, std::uint64_t index) {
  if (d.kind == ThrowDistribution::Kind::SphereArrival) return resolve_sphere_arrival(d, seed, index);
  Rng rng(seed, index, /*stream*/ 2);
  ResolvedThrow t;
  Eigen::Vector3d release, aim;
  for (int i = 0; i < 3; ++i) release[i] = d.release.mean[i] + d.release.sigma[i] * rng.normal();
  for (int i = 0; i < 3; ++i) aim[i] = d.aim.mean[i] + d.aim.sigma[i] * rng.normal();
  t.flight_time = std::clamp(d.flight_mean + d.flight_sigma * rng.normal(), d.flight_min, d.flight_max);
  // Never release below a hand's height above the floor.
  release.z() = std::max(release.z(), 0.3);
  const double T = t.flight_time;
  t.release.p = release;
  t.release.v = (aim - release) / T + Eigen::Vector3d(0, 0, 0.5 * kGravity * T);
  t.aim = aim;
  return t;
}

ThrowStats throw_statistics(const ThrowDistribution& d, std::uint64_t seed, int count) {
  if (count < 1) throw InputError("throws: --count must be >= 1, got " + std::to_string(count));
  ThrowStats s;
  s.count = count;
  s.speed_min = s.flight_min = INFINITY;
  s.speed_max = s.flight_max = -INFINITY;
  Eigen::Vector3d rel_sq = Eigen::Vector3d::Zero(), arr_sq = Eigen::Vector3d::Zero();
  for (int i = 0; i < count; ++i) {
    const ResolvedThrow t = resolve_throw(d, seed, static_cast<std::uint64_t>(i));
    const double speed = t.release.v.norm();
    s.speed_mean += speed;
    s.speed_min = std::min(s.speed_min, speed);
    s.speed_max = std::max(s.speed_max, speed);
    s.flight_mean += t.flight_time;
    s.flight_min = std::min(s.flight_min, t.flight_time);
    s.flight_max = std::max(s.flight_max, t.flight_time);
    s.release_mean += t.release.p;
    rel_sq += t.release.p.cwiseProduct(t.release.p);
    s.arrival_mean += t.aim;
    arr_sq += t.aim.cwiseProduct(t.aim);
  }
  const double n = count;
  s.speed_mean /= n;
  s.flight_mean /= n;
  s.release_mean /= n;
  s.arrival_mean /= n;
  s.release_std = (rel_sq / n - s.release_mean.cwiseProduct(s.release_mean)).cwiseMax(0.0).cwiseSqrt();
  s.arrival_std = (arr_sq / n - s.arrival_mean.cwiseProduct(s.arrival_mean)).cwiseMax(0.0).cwiseSqrt();
  return s;
}

void print_throw_statistics(const ThrowDistribution& d, const ThrowStats& s, std::uint64_t seed, std::ostream& out) {
  char buf[256];
  out << "distribution " << d.name << " (" << d.source << "), " << s.count << " throws, seed " << seed << "\n";
  if (!d.description.empty()) out << "  " << d.description << "\n";
  std::snprintf(buf, sizeof buf, "  release speed   mean %.2f m/s, range %.2f-%.2f\n", s.speed_mean, s.speed_min, s.speed_max);
  out << buf;
  std::snprintf(buf, sizeof buf, "  flight time     mean %.3f s, range %.3f-%.3f\n", s.flight_mean, s.flight_min, s.flight_max);
  out << buf;
  std::snprintf(buf, sizeof buf, "  release point   mean (%.2f, %.2f, %.2f) m, std (%.2f, %.2f, %.2f)\n", s.release_mean.x(),
                s.release_mean.y(), s.release_mean.z(), s.release_std.x(), s.release_std.y(), s.release_std.z());
  out << buf;
  std::snprintf(buf, sizeof buf, "  arrival point   mean (%.2f, %.2f, %.2f) m, std (%.2f, %.2f, %.2f)\n", s.arrival_mean.x(),
                s.arrival_mean.y(), s.arrival_mean.z(), s.arrival_std.x(), s.arrival_std.y(), s.arrival_std.z());
  out << buf;
}

}  // namespace catchsim
