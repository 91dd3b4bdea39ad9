#include "catchsim/sim/peer_scene.hpp"

#include "catchsim/sim/cup.hpp"

#include <LinearMath/btConvexHullComputer.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace catchsim {
namespace {

class CommandRecorder final : public TrialObserver {
 public:
  void step(long /*step*/, const StepRecord& s, const World& /*world*/) override {
    if (commands.empty()) {
      q0 = s.q;
      qd0 = s.qd;
      ball_p0 = s.ball_p;
      ball_v0 = s.ball_v;
    }
    commands.push_back(s.cmd);
  }
  std::vector<JointVector> commands;
  JointVector q0 = JointVector::Zero(), qd0 = JointVector::Zero();
  Eigen::Vector3d ball_p0 = Eigen::Vector3d::Zero(), ball_v0 = Eigen::Vector3d::Zero();
};

/// The shortest text that reads back as the same double.
std::string num(double v) {
  char b[32];
  for (int digits = 15; digits <= 17; ++digits) {
    std::snprintf(b, sizeof b, "%.*g", digits, v);
    if (std::strtod(b, nullptr) == v) break;
  }
  return b;
}

std::string vec(const Eigen::Vector3d& v) { return num(v.x()) + " " + num(v.y()) + " " + num(v.z()); }

/// URDF's rpy: R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Vector3d rpy(const Eigen::Matrix3d& R) {
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0)) + 0.0;  // + 0.0: no "-0" in the file
  if (std::abs(R(2, 0)) > 1.0 - 1e-12) return {std::atan2(-R(1, 2), R(1, 1)), pitch, 0.0};
  return {std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0))};
}

std::string origin(const Eigen::Isometry3d& X) {
  return "<origin xyz=\"" + vec(X.translation()) + "\" rpy=\"" + vec(rpy(X.linear())) + "\"/>";
}

/// A convex hull's faces by Bullet's hull computer, as an OBJ: what the peers' hull of its points is.
std::string hull_obj(const Mesh& mesh, const Eigen::Vector3d& scale) {
  std::vector<double> points;
  for (const Eigen::Vector3f& v : mesh.vertices)
    for (int k = 0; k < 3; ++k) points.push_back(static_cast<double>(v[k]) * scale[k]);
  btConvexHullComputer hull;
  hull.compute(points.data(), 3 * static_cast<int>(sizeof(double)), static_cast<int>(mesh.vertices.size()), 0.0, 0.0);
  std::ostringstream out;
  out << "# a convex hull written by catchsim bench-peers\n";
  // The computer works on rounded coordinates (its corners move by microns): each corner is written
  // as the piece's own point nearest it.
  for (int i = 0; i < hull.vertices.size(); ++i) {
    const Eigen::Vector3d corner(hull.vertices[i].x(), hull.vertices[i].y(), hull.vertices[i].z());
    Eigen::Vector3d nearest = corner;
    double best = INFINITY;
    for (std::size_t k = 0; k < points.size(); k += 3) {
      const Eigen::Vector3d p(points[k], points[k + 1], points[k + 2]);
      if ((p - corner).norm() < best) best = (p - corner).norm(), nearest = p;
    }
    out << "v " << vec(nearest) << "\n";
  }
  for (int f = 0; f < hull.faces.size(); ++f) {
    const btConvexHullComputer::Edge* start = &hull.edges[hull.faces[f]];
    const btConvexHullComputer::Edge* e = start;
    out << "f";
    do {
      out << " " << e->getSourceVertex() + 1;
      e = e->getNextEdgeOfFace();
    } while (e != start);
    out << "\n";
  }
  return out.str();
}

const std::string kEngine = "catchsim (Bullet " + std::to_string(BT_BULLET_VERSION / 100) + "." +
                            std::to_string(BT_BULLET_VERSION % 100) + ", btMultiBody)";

nlohmann::json json_of(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
nlohmann::json json_of(const JointVector& v) {
  nlohmann::json j = nlohmann::json::array();
  for (int k = 0; k < kDof; ++k) j.push_back(v[k]);
  return j;
}
nlohmann::json json_of(const std::vector<Eigen::Vector3d>& points) {
  nlohmann::json j = nlohmann::json::array();
  for (const Eigen::Vector3d& p : points) j.push_back(json_of(p));
  return j;
}
nlohmann::json json_of(const SurfaceContact& s) {
  return {{"restitution", s.restitution_at(s.reference_speed)}, {"friction", s.friction}};
}

}  // namespace

PeerScene record_peer_scene(const RobotModel& model, const RobotDescription& description, const TrialConfig& config,
                            const Throw& release) {
  CommandRecorder recorder;
  run_trial(model, description, config, release, &recorder);
  PeerScene s;
  s.description = with_cup(description, config.cup, config.world.cup_link);
  s.cup_link = config.world.cup_link;
  for (const auto& j : model.joints) s.joints.push_back(j.name);
  s.world = config.world;
  s.world.contact.physics_dt = s.world.contact.finest_physics_dt = s.world.dt;
  s.world.ball.drag = s.world.ball.magnus = false;
  s.world.ball.spin.setZero();
  s.q0 = recorder.q0;
  s.qd0 = recorder.qd0;
  s.ball_p0 = recorder.ball_p0;
  s.ball_v0 = recorder.ball_v0;
  s.commands = std::move(recorder.commands);
  return s;
}

PeerRun run_peer_scene(const PeerScene& scene, const RobotModel& model) {
  World world(scene.description, model, scene.world);
  const int cup = scene.description.link_index(scene.cup_link);
  world.set_robot_state(scene.q0, scene.qd0);
  world.set_ball_state(scene.ball_p0, scene.ball_v0);
  PeerRun r;
  r.ball.reserve(scene.commands.size() + 1);
  r.cup.reserve(scene.commands.size() + 1);
  r.ball.push_back(world.ball_position());
  r.cup.push_back(world.link_frame(cup).translation());
  const auto start = std::chrono::steady_clock::now();
  for (const JointVector& cmd : scene.commands) {
    world.command_velocities(cmd);
    world.step();
    if (r.first_contact < 0) {
      const BallContacts c = world.ball_contacts();
      if (c.floor || c.robot || c.robot_impulse) r.first_contact = static_cast<long>(r.ball.size()) - 1;
    }
    r.ball.push_back(world.ball_position());
    r.cup.push_back(world.link_frame(cup).translation());
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

std::string peer_urdf(const RobotDescription& d, const std::string& dir) {
  std::ostringstream u;
  u << "<?xml version=\"1.0\"?>\n<!-- Written by catchsim bench-peers from " << d.source
    << " and its cup: collision shapes and inertials only -->\n<robot name=\"catchsim_peer\">\n";
  int meshes = 0;
  for (const LinkDescription& L : d.links) {
    u << "  <link name=\"" << L.name << "\">\n";
    if (L.mass > 0.0) {
      const Eigen::Matrix3d& I = L.inertia;
      u << "    <inertial>" << origin(L.X_LI) << "<mass value=\"" << num(L.mass) << "\"/><inertia ixx=\"" << num(I(0, 0))
        << "\" ixy=\"" << num(I(0, 1)) << "\" ixz=\"" << num(I(0, 2)) << "\" iyy=\"" << num(I(1, 1)) << "\" iyz=\""
        << num(I(1, 2)) << "\" izz=\"" << num(I(2, 2)) << "\"/></inertial>\n";
    }
    for (const Shape& s : L.collisions) {
      u << "    <collision>" << origin(s.X_LS) << "<geometry>";
      switch (s.type) {
        case ShapeType::Box: u << "<box size=\"" << vec(s.box_size) << "\"/>"; break;
        case ShapeType::Cylinder: u << "<cylinder radius=\"" << num(s.radius) << "\" length=\"" << num(s.length) << "\"/>"; break;
        case ShapeType::Sphere: u << "<sphere radius=\"" << num(s.radius) << "\"/>"; break;
        case ShapeType::Mesh: {
          if (!s.mesh) {
            u << "<mesh filename=\"" << std::filesystem::absolute(s.mesh_path).string() << "\" scale=\"" << vec(s.mesh_scale)
              << "\"/>";
            break;
          }
          const std::string name = "meshes/" + L.name + "_hull" + std::to_string(meshes++) + ".obj";
          fields::write_file(dir + "/" + name, hull_obj(*s.mesh, s.mesh_scale));
          u << "<mesh filename=\"" << name << "\"/>";
          break;
        }
      }
      u << "</geometry></collision>\n";
    }
    u << "  </link>\n";
  }
  for (const JointDescription& j : d.joints) {
    const char* type = j.kind == JointKind::Revolute ? "revolute" : j.kind == JointKind::Prismatic ? "prismatic" : "fixed";
    u << "  <joint name=\"" << j.name << "\" type=\"" << type << "\"><parent link=\""
      << d.links[static_cast<std::size_t>(j.parent_link)].name << "\"/><child link=\""
      << d.links[static_cast<std::size_t>(j.child_link)].name << "\"/>" << origin(j.X_PJ);
    if (j.kind != JointKind::Fixed)
      u << "<axis xyz=\"" << vec(j.axis) << "\"/><limit lower=\"" << num(j.lower) << "\" upper=\"" << num(j.upper)
        << "\" effort=\"" << num(j.effort) << "\" velocity=\"" << num(j.velocity) << "\"/>";
    u << "</joint>\n";
  }
  u << "</robot>\n";
  return u.str();
}

void write_peer_scene(const PeerScene& scene, const PeerRun& reference, double us_per_step, const std::string& dir) {
  std::filesystem::create_directories(dir + "/meshes");
  fields::write_file(dir + "/robot.urdf", peer_urdf(scene.description, dir));
  nlohmann::json effort = nlohmann::json::array();
  for (const std::string& name : scene.joints)
    effort.push_back(scene.description.joints[static_cast<std::size_t>(scene.description.joint_index(name))].effort);
  nlohmann::json commands = nlohmann::json::array();
  for (const JointVector& c : scene.commands) commands.push_back(json_of(c));
  const WorldParams& w = scene.world;
  const LinkDescription& cup_link = scene.description.links[static_cast<std::size_t>(scene.description.link_index(scene.cup_link))];
  nlohmann::json j = {
      {"format", "catchsim-peer-scene/1"},
      {"urdf", "robot.urdf"},
      {"dt", w.dt},
      {"steps", scene.commands.size()},
      {"gravity", {0.0, 0.0, -kGravity}},
      {"solver_iterations", w.contact.solver_iterations},
      {"contact",
       {{"erp2", w.contact.erp2},
        {"processing_threshold", w.contact.processing_threshold},
        {"solver_residual", w.contact.solver_residual},
        {"warm_start", w.contact.warm_start}}},
      {"joints", scene.joints},
      {"effort", effort},
      {"q0", json_of(scene.q0)},
      {"qd0", json_of(scene.qd0)},
      {"commands", commands},
      {"ball",
       {{"radius", w.ball.radius},
        {"mass", w.ball.mass},
        {"inertia_factor", w.ball.inertia_factor},
        {"p0", json_of(scene.ball_p0)},
        {"v0", json_of(scene.ball_v0)}}},
      // Each surface's restitution and friction are the ball's pair with it (the pair table's, at
      // its reference speed), not a per-body value to be combined.
      {"floor", json_of(w.floor)},
      {"links", json_of(w.links)},
      {"cup", {{"link", scene.cup_link}}},
      {"catchsim",
       {{"engine", kEngine},
        {"ball", json_of(reference.ball)},
        {"cup", json_of(reference.cup)},
        {"first_contact_step", reference.first_contact},
        {"us_per_step_median", us_per_step}}}};
  if (cup_link.surface) j["cup"].update(json_of(*cup_link.surface));
  fields::write_file(dir + "/scene.json", j.dump() + "\n");
}

void write_peer_result(const PeerScene& scene, const PeerRun& run, double us_median, double us_best,
                       const std::string& path) {
  const nlohmann::json j = {{"engine", kEngine},
                            {"steps", scene.commands.size()},
                            {"dt", scene.world.dt},
                            {"us_per_step_median", us_median},
                            {"us_per_step_best", us_best},
                            {"ball", json_of(run.ball)},
                            {"cup", json_of(run.cup)},
                            {"notes", {"the world a trial steps (World::step), at one physics step per command"}}};
  fields::write_file(path, j.dump() + "\n");
}

}  // namespace catchsim
