#include "catchsim/throws/throws.hpp"

#include "catchsim/throws/random.hpp"
#include "catchsim/planners/ball.hpp"
#include "catchsim/core/fields.hpp"
#include "catchsim/robot/kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <ostream>

namespace catchsim {
namespace {

/// Ranges whose ends must be ordered: "field: min must be <= max, got 2 > 1".
void require_ordered(const std::string& file, const std::string& field, double lo, double hi) {
  if (!(lo <= hi))
    throw InputError(file + ": " + field + ": min must be <= max, got " + format_value(lo) + " > " + format_value(hi));
}

}  // namespace

void Throw::fields(fields::Archive& a) {
  a.vector3("p", p, fields::closed(-kBallPositionLimit, kBallPositionLimit));
  a.vector3("v", v, fields::closed(-kBallVelocityLimit, kBallVelocityLimit));
}

std::string throw_json(const Throw& t) { return fields::to_json(t); }

Throw throw_from_json(const std::string& text, const std::string& where) {
  Throw t;
  fields::from_json(text, where, t);
  return t;
}

Throw nominal_throw(const RobotModel& model) {
  const EndEffector ee = forward_kinematics(model, model.q_start);
  Throw t;
  t.p = Eigen::Vector3d(2.8, 2.8, 1.5);
  const double T = 1.0;
  t.v.head<2>() = (ee.p_WE.head<2>() - t.p.head<2>()) / T;
  t.v.z() = (ee.p_WE.z() - t.p.z() + 0.5 * kGravity * T * T) / T;
  return t;
}

void Gaussian3::fields(fields::Archive& a) {
  a.vector3("mean", mean, fields::closed(-kBallPositionLimit, kBallPositionLimit));
  a.vector3("sigma", sigma, fields::closed(0.0, kBallPositionLimit));
}

void SphereArrival::fields(fields::Archive& a) {
  a.number("arrival_time", arrival_time, fields::above_up_to(0.0, 10.0));
  a.number("sphere_radius", sphere_radius, fields::closed(0.0, 10.0));
  a.nested("height", [&](fields::Archive& h) {
    h.number("min", height_min, fields::above_up_to(0.0, kBallPositionLimit));
    h.number("max", height_max, fields::above_up_to(0.0, kBallPositionLimit));
  });
  a.nested("horizontal_speed", [&](fields::Archive& v) {
    v.number("min", speed_min, fields::above_up_to(0.0, kBallVelocityLimit));
    v.number("max", speed_max, fields::above_up_to(0.0, kBallVelocityLimit));
  });
  a.number("azimuth_spread_deg", azimuth_spread_deg, fields::closed(0.0, 180.0));
}

void SphereThrow::fields(fields::Archive& a) {
  a.number("arrival_time", arrival_time, fields::above_up_to(0.0, 10.0));
  a.number("sphere_radius", sphere_radius, fields::closed(0.0, 10.0));
  a.nested("release_height", [&](fields::Archive& h) {
    h.number("min", height_min, fields::above_up_to(0.0, kBallPositionLimit));
    h.number("max", height_max, fields::above_up_to(0.0, kBallPositionLimit));
  });
  a.nested("release_distance", [&](fields::Archive& d) {
    d.number("min", distance_min, fields::above_up_to(0.0, kBallPositionLimit));
    d.number("max", distance_max, fields::above_up_to(0.0, kBallPositionLimit));
  });
  a.number("azimuth_deg", azimuth_deg, fields::closed(-360.0, 360.0));
  a.number("azimuth_spread_deg", azimuth_spread_deg, fields::closed(0.0, 180.0));
}

void ThrowDistribution::fields(fields::Archive& a) {
  a.text("name", name);
  a.text("description", description, fields::Need::Optional);
  a.enumeration("kind", kind,
                {{"thrower", Kind::Thrower}, {"sphere_arrival", Kind::SphereArrival}, {"sphere_throw", Kind::SphereThrow}},
                fields::Need::Optional);
  if (kind == Kind::SphereArrival) {
    sphere.fields(a);
    return;
  }
  if (kind == Kind::SphereThrow) {
    sphere_throw.fields(a);
    return;
  }
  a.object("release", release);
  a.object("aim", aim);
  a.nested("flight_time", [&](fields::Archive& f) {
    f.number("mean", flight_mean, fields::above_up_to(0.0, 10.0));
    f.number("sigma", flight_sigma, fields::closed(0.0, 10.0));
    f.number("min", flight_min, fields::above_up_to(0.0, 10.0));
    f.number("max", flight_max, fields::above_up_to(0.0, 10.0));
  });
}

void validate_distribution(const ThrowDistribution& d, const std::string& where) {
  fields::validate(fields::of(d), where);
  if (d.name.empty()) throw InputError(where + ": name: must be a non-empty string");
  if (d.kind == ThrowDistribution::Kind::SphereArrival) {
    require_ordered(where, "height", d.sphere.height_min, d.sphere.height_max);
    require_ordered(where, "horizontal_speed", d.sphere.speed_min, d.sphere.speed_max);
    return;
  }
  if (d.kind == ThrowDistribution::Kind::SphereThrow) {
    require_ordered(where, "release_height", d.sphere_throw.height_min, d.sphere_throw.height_max);
    require_ordered(where, "release_distance", d.sphere_throw.distance_min, d.sphere_throw.distance_max);
    return;
  }
  require_ordered(where, "flight_time", d.flight_min, d.flight_max);
  if (d.release.mean.z() <= 0.0)
    throw InputError(where + ": release.mean[2]: release height must be > 0, got " + format_value(d.release.mean.z()));
}

ThrowDistribution load_throw_distribution(const std::string& path, const RobotModel& model) {
  ThrowDistribution d;
  const std::string text = fields::read_file(path, "throw distribution", 1u << 20);
  // A throws CSV given where a distribution goes: say where it belongs rather than how it fails as JSON.
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos || text[first] != '{') {
    const bool csv = text.compare(first == std::string::npos ? 0 : first, 2, "px") == 0 ||
                     text.find(",px,") != std::string::npos || text.find("px,py,pz") != std::string::npos;
    throw InputError(path + ": not a throw distribution (a JSON object, as in assets/throws/)" +
                     (csv ? std::string("; it is a throws CSV: campaign, converge and run take it as --throws-file, "
                                        "bench-planners too")
                          : std::string()));
  }
  fields::from_json(text, path, d);
  d.source = path;
  validate_distribution(d, path);
  if (d.kind != ThrowDistribution::Kind::Thrower) {
    const EndEffector ee = forward_kinematics(model, model.q_start);
    d.sphere_center_W = ee.p_WE;
    d.approach_azimuth = std::atan2(ee.n_W.y(), ee.n_W.x());
  }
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

ResolvedThrow resolve_sphere_throw(const ThrowDistribution& d, std::uint64_t seed, std::uint64_t index) {
  Rng rng(seed, index, /*stream*/ 3);
  const SphereThrow& p = d.sphere_throw;
  Eigen::Vector3d u;
  do {
    u = Eigen::Vector3d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
  } while (u.squaredNorm() > 1.0);
  const Eigen::Vector3d c = d.sphere_center_W + p.sphere_radius * u;
  const double az = (p.azimuth_deg + rng.uniform(-p.azimuth_spread_deg, p.azimuth_spread_deg)) * (kPi / 180.0);
  const double distance = rng.uniform(p.distance_min, p.distance_max);
  const double height = rng.uniform(p.height_min, p.height_max);
  const double T = p.arrival_time;
  ResolvedThrow t;
  t.release.p = Eigen::Vector3d(c.x() + distance * std::cos(az), c.y() + distance * std::sin(az), height);
  t.release.v = (c - t.release.p) / T + Eigen::Vector3d(0, 0, 0.5 * kGravity * T);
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
  } else if (d.kind == ThrowDistribution::Kind::SphereThrow) {
    const SphereThrow& p = d.sphere_throw;
    std::snprintf(buf, sizeof buf,
                  "released %.1f-%.1f m away at %.1f-%.1f m high, azimuth %.0f +-%.0f deg, through a %.2f m sphere "
                  "around the start catch point after %.2f s",
                  p.distance_min, p.distance_max, p.height_min, p.height_max, p.azimuth_deg, p.azimuth_spread_deg,
                  p.sphere_radius, p.arrival_time);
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
  if (d.kind == ThrowDistribution::Kind::SphereThrow) return resolve_sphere_throw(d, seed, index);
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
