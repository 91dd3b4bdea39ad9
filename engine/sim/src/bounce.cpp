#include "catchsim/sim/bounce.hpp"

#include "catchsim/planners/ball.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <ostream>

namespace catchsim {
namespace {

// Far from the robot at its start pose, so that the ball meets nothing but the floor.
const Eigen::Vector3d kSite(-40.0, -40.0, 0.0);
constexpr double kShotGap = 0.05;  // m between the ball and the surface when a shot starts
constexpr double kMaxSeconds = 10.0;

double degrees(double rad) { return rad * 180.0 / kPi; }

double kinetic(const BallParams& b, const Eigen::Vector3d& v, const Eigen::Vector3d& w) {
  const double I = b.inertia_factor * b.mass * b.radius * b.radius;
  return 0.5 * b.mass * v.squaredNorm() + 0.5 * I * w.squaredNorm();
}

/// The rebound's figures from the velocities and spins before and after the contact and the apex.
void measure_rebound(const BounceSetup& s, const Eigen::Vector3d& v_in, const Eigen::Vector3d& w_in,
                     const Eigen::Vector3d& v_out, const Eigen::Vector3d& w_out, double apex, BounceResult& out) {
  const double r = s.ball.radius;
  const double vn_in = -v_in.z();
  out.impact_speed = v_in.norm();
  out.impact_angle_deg = degrees(std::atan2(vn_in, std::hypot(v_in.x(), v_in.y())));
  out.model_cor = s.surface.restitution_at(vn_in);
  out.spin_in = w_in;
  out.energy_in = kinetic(s.ball, v_in, w_in);
  if (out.left_surface) {
    out.rebound_speed = v_out.norm();
    out.rebound_angle_deg = degrees(std::atan2(v_out.z(), std::hypot(v_out.x(), v_out.y())));
    out.rebound_height = apex - r - kSite.z();
    out.cor = v_out.z() / vn_in;
    // The contact point's velocity along x: v_x + (w x (0, 0, -r))_x = v_x - r w_y.
    const double slip_in = v_in.x() - r * w_in.y(), slip_out = v_out.x() - r * w_out.y();
    out.tangential_cor = std::abs(slip_in) > 1e-9 ? -slip_out / slip_in : 0.0;
    out.spin_out = w_out;
    out.energy_out = kinetic(s.ball, v_out, w_out);
  }
}

}  // namespace

BounceResult run_bounce(const RobotModel& model, const RobotDescription& description, const BounceSetup& s) {
  const bool drop = s.height >= 0.0;
  if (!drop && !(s.speed > 0.0 && std::isfinite(s.speed)))
    throw InputError("bounce: give a drop height or a speed above 0");
  if (!(s.angle_deg > 0.0 && s.angle_deg <= 90.0))
    throw InputError("bounce: the angle from the surface must be in (0, 90] degrees, got " + format_value(s.angle_deg));
  if (drop && s.angle_deg != 90.0) throw InputError("bounce: a drop falls at 90 degrees; give a speed to shoot at an angle");
  WorldParams w;
  w.dt = s.dt;
  w.ball = s.ball;
  w.ball.spin = s.spin;
  w.contact = s.contact;
  w.contact.step_near_floor = true;
  w.floor = s.surface;
  w.links = s.surface;
  World world(description, model, w);

  const double r = s.ball.radius;
  const double a = s.angle_deg * kPi / 180.0;
  const Eigen::Vector3d p0 = kSite + Eigen::Vector3d(0, 0, r + (drop ? s.height : kShotGap));
  const Eigen::Vector3d v0 = drop ? Eigen::Vector3d::Zero() : Eigen::Vector3d(s.speed * std::cos(a), 0, -s.speed * std::sin(a));
  world.set_ball_state(p0, v0, s.spin);

  BounceResult out;
  enum class Phase { Approach, Contact, Rising, Done } phase = Phase::Approach;
  Eigen::Vector3d v_in = v0, w_in = s.spin, v_out = Eigen::Vector3d::Zero(), w_out = Eigen::Vector3d::Zero();
  double t = 0.0, t_touch = 0.0, apex = 0.0;
  world.set_physics_step_observer([&](const BallContacts& c) {
    t += s.dt / world.last_substeps();
    const Eigen::Vector3d v = world.ball_velocity(), spin = world.ball_spin();
    switch (phase) {
      case Phase::Approach:
        if (!c.floor) {
          v_in = v;
          w_in = spin;
          return;
        }
        phase = Phase::Contact;
        t_touch = t;
        [[fallthrough]];
      case Phase::Contact:
        out.penetration = std::max(out.penetration, c.floor_penetration);
        ++out.physics_steps_in_contact;
        if (c.floor || v.z() <= 0.0) return;
        phase = Phase::Rising;
        out.left_surface = true;
        out.contact_time = t - t_touch;
        v_out = v;
        w_out = spin;
        apex = world.ball_position().z();
        return;
      case Phase::Rising:
        apex = std::max(apex, world.ball_position().z());
        if (v.z() <= 0.0) phase = Phase::Done;
        return;
      case Phase::Done: return;
    }
  });
  const long steps = std::lround(kMaxSeconds / s.dt);
  for (long k = 0; k < steps && phase != Phase::Done; ++k) {
    world.step();
    if (!world.state_finite()) throw InputError("bounce: the ball's state stopped being finite");
    // A ball that stays on the surface (its pair gives it less than Bullet's restitution
    // threshold) has no rebound; a second of contact says so.
    if (phase == Phase::Contact && t - t_touch > 1.0) break;
  }
  if (phase == Phase::Approach) throw InputError("bounce: the ball never reached the surface");

  measure_rebound(s, v_in, w_in, v_out, w_out, apex, out);
  return out;
}

void print_bounce(const BounceResult& r, const BounceSetup& s, std::ostream& out) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "bounce: %s on %s, %s, %s air drag; physics step %g ms (%g ms near the surface)\n",
                s.ball.name.empty() ? "ball" : s.ball.name.c_str(), s.surface.material.c_str(),
                s.height >= 0.0 ? ("dropped from " + format_value(s.height) + " m").c_str()
                                : ("shot at " + format_value(s.speed) + " m/s, " + format_value(s.angle_deg) + " deg").c_str(),
                s.ball.drag ? "with" : "without", 1e3 * s.contact.physics_dt, 1e3 * s.contact.finest_physics_dt);
  out << buf;
  std::snprintf(buf, sizeof buf, "impact: %.4f m/s at %.2f deg from the surface, spin (%.2f, %.2f, %.2f) rad/s\n",
                r.impact_speed, r.impact_angle_deg, r.spin_in.x(), r.spin_in.y(), r.spin_in.z());
  out << buf;
  if (!r.left_surface) {
    out << "rebound: none; the ball stayed on the surface\n";
    return;
  }
  std::snprintf(buf, sizeof buf,
                "rebound: %.4f m/s at %.2f deg, height %.4f m, spin (%.2f, %.2f, %.2f) rad/s\n"
                "normal COR %.4f (the pair's %.4f at this speed), tangential COR %.4f\n"
                "contact %.3f ms (%d physics steps), deepest %.3f mm; energy %.4f J -> %.4f J\n",
                r.rebound_speed, r.rebound_angle_deg, r.rebound_height, r.spin_out.x(), r.spin_out.y(), r.spin_out.z(),
                r.cor, r.model_cor, r.tangential_cor, 1e3 * r.contact_time, r.physics_steps_in_contact,
                1e3 * r.penetration, r.energy_in, r.energy_out);
  out << buf;
}

std::string bounce_json(const BounceResult& r, const BounceSetup& s) {
  auto vec = [](const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); };
  const nlohmann::json j = {
      {"ball", s.ball.name},
      {"ball_material", s.ball.material},
      {"surface", s.surface.material},
      {"drop_height", s.height >= 0.0 ? nlohmann::json(s.height) : nlohmann::json(nullptr)},
      {"shot_speed", s.height >= 0.0 ? nlohmann::json(nullptr) : nlohmann::json(s.speed)},
      {"shot_angle_deg", s.angle_deg},
      {"drag", s.ball.drag},
      {"physics_dt", s.contact.physics_dt},
      {"finest_physics_dt", s.contact.finest_physics_dt},
      {"penetration_budget", s.contact.penetration_budget},
      {"impact_speed", r.impact_speed},
      {"impact_angle_deg", r.impact_angle_deg},
      {"spin_in", vec(r.spin_in)},
      {"left_surface", r.left_surface},
      {"rebound_height", r.rebound_height},
      {"rebound_speed", r.rebound_speed},
      {"rebound_angle_deg", r.rebound_angle_deg},
      {"cor", r.cor},
      {"model_cor", r.model_cor},
      {"tangential_cor", r.tangential_cor},
      {"spin", vec(r.spin_out)},
      {"contact_time", r.contact_time},
      {"physics_steps_in_contact", r.physics_steps_in_contact},
      {"penetration", r.penetration},
      {"energy_in", r.energy_in},
      {"energy_out", r.energy_out}};
  return j.dump(2) + "\n";
}

}  // namespace catchsim
