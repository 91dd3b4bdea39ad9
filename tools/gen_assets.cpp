/// catchsim_gen_assets: writes the robot's URDF and OBJ meshes from the robot description.
///
///   catchsim_gen_assets --assets DIR [--out DIR]
///
/// Reads DIR/robot/ur10_ridgeback.json (geometry and limits, through catchsim::load_robot_model)
/// and DIR/robot/links.json (masses, effort limits, shapes), and writes
/// OUT/robot/ur10_ridgeback.urdf and OUT/robot/meshes/*.obj (OUT defaults to DIR). The output is
/// byte-for-byte deterministic: every number is printed with a fixed number of decimals.
///
/// URDF conventions (the Bullet loader and the FK tests rely on them):
/// - world -> base_x (prismatic, x) -> base_x_carriage -> base_y (prismatic, y) -> base_link, whose
///   frame is the base frame B on the floor; fixed arm_mount -> arm_base (the arm frame A).
/// - UR link L_i = D_{i-1} * Rz(q_i): shoulder_pan's origin is rpy (0 0 pi) in arm_base, and joint
///   i+1's origin in L_i is xyz (a_i 0 d_i), rpy (alpha_i 0 0).
/// - fixed flange (xyz 0 0 d6 in wrist_3_link) -> cup, whose frame is DH frame 6.

#include "catchsim/tools/gen_assets.hpp"

#include "catchsim/robot/links_spec.hpp"
#include "catchsim/robot/robot_model.hpp"
#include "catchsim/robot/types.hpp"

#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

namespace catchsim::assetgen {
namespace {

using Eigen::Vector3d;

// ---------------------------------------------------------------------------------------------
// Number formatting: fixed decimals, trailing zeros removed, no negative zero.

std::string fmt(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string s(buf);
  if (s.find('.') != std::string::npos) {
    while (!s.empty() && s.back() == '0') s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

constexpr int kUrdfDecimals = 12;  // lengths, angles, masses and inertias in the URDF
constexpr int kMeshDecimals = 6;   // mesh vertices (micrometres)

std::string num(double v) { return fmt(v, kUrdfDecimals); }
std::string vec3(double x, double y, double z) { return num(x) + " " + num(y) + " " + num(z); }
std::string vec3(const Vector3d& v) { return vec3(v.x(), v.y(), v.z()); }

// ---------------------------------------------------------------------------------------------
// Meshes.

struct Mesh {
  std::vector<Vector3d> v;
  std::vector<std::array<int, 3>> f;
  int add(const Vector3d& p) {
    v.push_back(p);
    return static_cast<int>(v.size()) - 1;
  }
};

/// Surface of revolution about `axis` through `origin`: profile points are (radius, height along
/// the axis). Outward normals lie to the right of the profile's direction of travel in the
/// (radius, height) plane; a point with radius 0 becomes a single apex vertex.
void lathe(Mesh& m, const Vector3d& origin, const Vector3d& axis,
           const std::vector<std::array<double, 2>>& profile, int segments) {
  const Vector3d u = axis.normalized();
  const Vector3d ref = std::abs(u.x()) < 0.9 ? Vector3d::UnitX() : Vector3d::UnitY();
  const Vector3d e1 = u.cross(ref).cross(u).normalized();
  const Vector3d e2 = u.cross(e1);
  std::vector<std::vector<int>> rings;
  for (const auto& rz : profile) {
    std::vector<int> ring;
    if (rz[0] == 0.0) {
      ring.push_back(m.add(origin + rz[1] * u));
    } else {
      for (int k = 0; k < segments; ++k) {
        const double t = 2.0 * kPi * k / segments;
        ring.push_back(m.add(origin + rz[1] * u + rz[0] * (std::cos(t) * e1 + std::sin(t) * e2)));
      }
    }
    rings.push_back(std::move(ring));
  }
  for (std::size_t j = 0; j + 1 < rings.size(); ++j) {
    const auto& a = rings[j];
    const auto& b = rings[j + 1];
    for (int k = 0; k < segments; ++k) {
      const int k1 = (k + 1) % segments;
      auto at = [&](const std::vector<int>& r, int i) {
        return r.size() == 1 ? r[0] : r[static_cast<std::size_t>(i)];
      };
      if (a.size() > 1) m.f.push_back({at(a, k), at(a, k1), at(b, k1)});
      if (b.size() > 1) m.f.push_back({at(a, k), at(b, k1), at(b, k)});
    }
  }
}

/// Closed cylinder between two points.
void cylinder(Mesh& m, const Vector3d& p0, const Vector3d& p1, double r, int segments) {
  const double len = (p1 - p0).norm();
  lathe(m, p0, p1 - p0, {{0.0, 0.0}, {r, 0.0}, {r, len}, {0.0, len}}, segments);
}

/// Closed cylinder centred at `centre` along `axis`.
void cylinder_centred(Mesh& m, const Vector3d& centre, const Vector3d& axis, double r, double len,
                      int segments) {
  const Vector3d u = axis.normalized();
  cylinder(m, centre - 0.5 * len * u, centre + 0.5 * len * u, r, segments);
}

/// Axis-aligned box.
void box(Mesh& m, const Vector3d& centre, const Vector3d& size) {
  const int base = static_cast<int>(m.v.size());
  for (int i = 0; i < 8; ++i) {
    const Vector3d s((i & 1) ? 0.5 : -0.5, (i & 2) ? 0.5 : -0.5, (i & 4) ? 0.5 : -0.5);
    m.add(centre + s.cwiseProduct(size));
  }
  // Corner index bits: x = 1, y = 2, z = 4. Each face is wound counter-clockwise seen from outside.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.f.push_back({base + q[0], base + q[1], base + q[2]});
    m.f.push_back({base + q[0], base + q[2], base + q[3]});
  }
}

std::string obj_text(const std::string& name, const Mesh& m) {
  std::string out;
  out += "# " + name + ".obj: generated by catchsim_gen_assets from ur10_ridgeback.json and "
         "links.json; do not edit.\n";
  out += "# " + std::to_string(m.v.size()) + " vertices, " + std::to_string(m.f.size()) +
         " triangles, metres, in the link frame.\n";
  out += "o " + name + "\n";
  for (const auto& p : m.v)
    out += "v " + fmt(p.x(), kMeshDecimals) + " " + fmt(p.y(), kMeshDecimals) + " " +
           fmt(p.z(), kMeshDecimals) + "\n";
  for (const auto& t : m.f)
    out += "f " + std::to_string(t[0] + 1) + " " + std::to_string(t[1] + 1) + " " +
           std::to_string(t[2] + 1) + "\n";
  return out;
}

// ---------------------------------------------------------------------------------------------
// URDF.

struct Inertia {
  double mass = 0.0;
  Vector3d com = Vector3d::Zero();
  Eigen::Matrix3d I = Eigen::Matrix3d::Zero();  // about the centre of mass, in the link frame
};

/// Solid cylinder of radius r and length l with its axis along the unit vector u.
Eigen::Matrix3d cylinder_inertia(double m, double r, double l, const Vector3d& u) {
  const double across = m * (3.0 * r * r + l * l) / 12.0;
  const double along = m * r * r / 2.0;
  const Eigen::Matrix3d uu = u * u.transpose();
  return across * (Eigen::Matrix3d::Identity() - uu) + along * uu;
}

Eigen::Matrix3d box_inertia(double m, const Vector3d& s) {
  return Eigen::Vector3d(m * (s.y() * s.y() + s.z() * s.z()) / 12.0,
                         m * (s.x() * s.x() + s.z() * s.z()) / 12.0,
                         m * (s.x() * s.x() + s.y() * s.y()) / 12.0)
      .asDiagonal();
}

/// rpy of a rotation taking the z axis onto the unit vector u (R = Rz(yaw) Ry(pitch)).
Vector3d rpy_z_to(const Vector3d& u) {
  return Vector3d(0.0, std::atan2(std::hypot(u.x(), u.y()), u.z()), std::atan2(u.y(), u.x()));
}

class UrdfWriter {
 public:
  std::string text;

  void line(int indent, const std::string& s) { text += std::string(static_cast<std::size_t>(indent) * 2, ' ') + s + "\n"; }

  static std::string origin(const Vector3d& xyz, const Vector3d& rpy) {
    return "<origin xyz=\"" + vec3(xyz) + "\" rpy=\"" + vec3(rpy) + "\"/>";
  }

  void inertial(const Inertia& in) {
    line(2, "<inertial>");
    line(3, origin(in.com, Vector3d::Zero()));
    line(3, "<mass value=\"" + num(in.mass) + "\"/>");
    const auto& I = in.I;
    line(3, "<inertia ixx=\"" + num(I(0, 0)) + "\" ixy=\"" + num(I(0, 1)) + "\" ixz=\"" +
                num(I(0, 2)) + "\" iyy=\"" + num(I(1, 1)) + "\" iyz=\"" + num(I(1, 2)) +
                "\" izz=\"" + num(I(2, 2)) + "\"/>");
    line(2, "</inertial>");
  }

  void visual_mesh(const std::string& mesh, const std::string& material) {
    line(2, "<visual>");
    line(3, origin(Vector3d::Zero(), Vector3d::Zero()));
    line(3, "<geometry><mesh filename=\"meshes/" + mesh + ".obj\"/></geometry>");
    line(3, "<material name=\"" + material + "\"/>");
    line(2, "</visual>");
  }

  void collision(const std::string& name, const Vector3d& xyz, const Vector3d& rpy,
                 const std::string& geometry) {
    line(2, "<collision name=\"" + name + "\">");
    line(3, origin(xyz, rpy));
    line(3, "<geometry>" + geometry + "</geometry>");
    line(2, "</collision>");
  }

  static std::string cyl(double r, double l) {
    return "<cylinder radius=\"" + num(r) + "\" length=\"" + num(l) + "\"/>";
  }
  static std::string box(const Vector3d& s) { return "<box size=\"" + vec3(s) + "\"/>"; }

  void joint(const std::string& name, const std::string& type, const std::string& parent,
             const std::string& child, const Vector3d& xyz, const Vector3d& rpy,
             const Vector3d* axis = nullptr, const JointLimits* limits = nullptr,
             double effort = 0.0) {
    line(1, "<joint name=\"" + name + "\" type=\"" + type + "\">");
    line(2, "<parent link=\"" + parent + "\"/>");
    line(2, "<child link=\"" + child + "\"/>");
    line(2, origin(xyz, rpy));
    if (axis != nullptr) line(2, "<axis xyz=\"" + vec3(*axis) + "\"/>");
    if (limits != nullptr)
      line(2, "<limit lower=\"" + num(limits->q_min) + "\" upper=\"" + num(limits->q_max) +
                  "\" effort=\"" + num(effort) + "\" velocity=\"" + num(limits->qd_max) + "\"/>");
    line(1, "</joint>");
  }
};

const char* const kArmLinks[kArmDof] = {"shoulder_link", "upper_arm_link", "forearm_link",
                                        "wrist_1_link", "wrist_2_link", "wrist_3_link"};
const char* const kArmMeshes[kArmDof] = {"shoulder", "upper_arm", "forearm",
                                         "wrist_1", "wrist_2", "wrist_3"};
constexpr double kAlpha[kArmDof] = {kPi / 2, 0.0, 0.0, kPi / 2, -kPi / 2, 0.0};

}  // namespace

GeneratedFiles generate_assets(const std::string& robot_json, const std::string& links_json) {
  const RobotModel model = load_robot_model(robot_json);
  const LinksSpec s = load_links_spec(links_json, model);
  const int n = s.mesh_segments;
  GeneratedFiles meshes;
  auto add_mesh = [&](const std::string& name, const Mesh& m) {
    meshes.emplace_back("robot/meshes/" + name + ".obj", obj_text(name, m));
  };

  UrdfWriter u;
  u.line(0, "<?xml version=\"1.0\"?>");
  u.line(0, "<!-- Generated by catchsim_gen_assets from ur10_ridgeback.json and links.json; do not "
            "edit. Regenerate: catchsim_gen_assets --assets assets -->");
  u.line(0, "<robot name=\"" + model.name + "\">");
  const std::pair<const char*, const char*> materials[] = {
      {"chassis", "0.2 0.2 0.2 1"}, {"ur_blue", "0.35 0.55 0.8 1"},
      {"ur_grey", "0.75 0.75 0.75 1"}, {"cup", "0.9 0.45 0.1 1"}};
  for (const auto& [name, rgba] : materials)
    u.line(1, std::string("<material name=\"") + name + "\"><color rgba=\"" + rgba +
                  "\"/></material>");

  const JointInfo& jx = model.joints[kBaseX];
  const JointInfo& jy = model.joints[kBaseY];
  u.line(1, "<link name=\"world\"/>");
  const Vector3d ux = Vector3d::UnitX(), uy = Vector3d::UnitY(), uz = Vector3d::UnitZ();
  const Vector3d zero = Vector3d::Zero();
  u.joint(jx.name, "prismatic", "world", "base_x_carriage", zero, zero, &ux, &jx.limits,
          s.base_effort);
  {
    // A massless-in-spirit carriage between the two prismatic joints; no geometry.
    const double c = 0.1;
    u.line(1, "<link name=\"base_x_carriage\">");
    u.inertial({s.carriage_mass, zero, box_inertia(s.carriage_mass, Vector3d(c, c, c))});
    u.line(1, "</link>");
  }
  u.joint(jy.name, "prismatic", "base_x_carriage", "base_link", zero, zero, &uy, &jy.limits,
          s.base_effort);
  {
    // Chassis: a box whose top is the deck at the arm mount height, wheels touching the floor.
    const double deck = model.p_BA.z();
    const Vector3d centre(0.0, 0.0, deck - 0.5 * s.chassis_size.z());
    u.line(1, "<link name=\"base_link\">");
    u.inertial({s.base_mass, centre, box_inertia(s.base_mass, s.chassis_size)});
    u.visual_mesh("chassis", "chassis");
    u.collision("chassis", centre, zero, UrdfWriter::box(s.chassis_size));
    u.line(1, "</link>");
    Mesh m;
    box(m, centre, s.chassis_size);
    for (const auto& xy : s.wheel_xy)
      cylinder_centred(m, Vector3d(xy[0], xy[1], s.wheel_radius), uy, s.wheel_radius,
                       s.wheel_width, n);
    add_mesh("chassis", m);
  }
  u.joint("arm_mount", "fixed", "base_link", "arm_base", model.p_BA,
          Vector3d(0.0, 0.0, model.yaw_BA));
  {
    const double h = s.arm_base_height;
    u.line(1, "<link name=\"arm_base\">");
    u.inertial({s.arm_base_mass, Vector3d(0.0, 0.0, 0.5 * h),
                cylinder_inertia(s.arm_base_mass, s.inertia_radius, h, uz)});
    u.visual_mesh("arm_base", "ur_grey");
    u.collision("arm_base", Vector3d(0.0, 0.0, 0.5 * h), zero,
                UrdfWriter::cyl(s.arm_base_radius, h));
    u.line(1, "</link>");
    Mesh m;
    cylinder(m, zero, Vector3d(0.0, 0.0, h), s.arm_base_radius, n);
    add_mesh("arm_base", m);
  }

  const double d[kArmDof] = {model.dh.d1, 0.0, 0.0, model.dh.d4, model.dh.d5, model.dh.d6};
  const double a[kArmDof] = {0.0, model.dh.a2, model.dh.a3, 0.0, 0.0, 0.0};
  const char* const dh_field[kArmDof] = {"d1", "a2", "a3", "d4", "d5", "d6"};
  for (int i = 0; i < kArmDof; ++i) {
    const auto si = static_cast<std::size_t>(i);
    const JointInfo& j = model.joints[si];
    const ArmLinkSpec& spec = s.arm[si];
    const std::string parent = i == 0 ? "arm_base" : kArmLinks[i - 1];
    const Vector3d xyz = i == 0 ? zero : Vector3d(a[i - 1], 0.0, d[i - 1]);
    const Vector3d rpy = i == 0 ? Vector3d(0.0, 0.0, kPi) : Vector3d(kAlpha[i - 1], 0.0, 0.0);
    u.joint(j.name, "revolute", parent, kArmLinks[i], xyz, rpy, &uz, &j.limits, spec.effort);

    // The link's segment runs from its origin to the next joint's origin (a_i, 0, d_i).
    const Vector3d tip(a[i], 0.0, d[i]);
    const double len = tip.norm();
    if (!(len > 0.0))
      throw InputError(model.source + ": ur10_dh." + dh_field[i] + ": link " + kArmLinks[i] +
                       " has zero length, got " + format_value(len));
    const Vector3d dir = tip / len;
    u.line(1, std::string("<link name=\"") + kArmLinks[i] + "\">");
    u.inertial({spec.mass, 0.5 * tip, cylinder_inertia(spec.mass, s.inertia_radius, len, dir)});
    u.visual_mesh(kArmMeshes[i], i % 2 == 0 ? "ur_blue" : "ur_grey");
    u.collision("link", 0.5 * tip, rpy_z_to(dir), UrdfWriter::cyl(spec.radius, len));
    Mesh m;
    cylinder(m, zero, tip, spec.radius, n);
    if (spec.housing.present) {
      // Around the next joint's axis: z of the next frame, Rx(alpha_i) z = (0, -sin, cos).
      const Vector3d axis(0.0, -std::sin(kAlpha[i]), std::cos(kAlpha[i]));
      u.collision("housing", tip, Vector3d(kAlpha[i], 0.0, 0.0),
                  UrdfWriter::cyl(spec.housing.radius, spec.housing.length));
      cylinder_centred(m, tip, axis, spec.housing.radius, spec.housing.length, n);
    }
    u.line(1, "</link>");
    add_mesh(kArmMeshes[i], m);
  }

  u.joint("flange", "fixed", kArmLinks[kArmDof - 1], "cup", Vector3d(0.0, 0.0, model.dh.d6), zero);
  {
    // The half-cut bottle: bottom plate from z = 0, wall up to the opening, axis +z.
    const double ri = s.cup_inner_radius, ro = ri + s.cup_wall, b = s.cup_bottom;
    const double depth = s.cup_inner_depth, top = b + depth;
    const double vb = kPi * ro * ro * b, vw = kPi * (ro * ro - ri * ri) * depth;
    const double mb = s.cup_mass * vb / (vb + vw), mw = s.cup_mass - mb;
    const double zb = 0.5 * b, zw = b + 0.5 * depth;
    const double zc = (mb * zb + mw * zw) / s.cup_mass;
    const double izz = mb * ro * ro / 2.0 + mw * (ro * ro + ri * ri) / 2.0;
    const double ixx = mb * (3.0 * ro * ro + b * b) / 12.0 + mb * (zb - zc) * (zb - zc) +
                       mw * (3.0 * (ro * ro + ri * ri) + depth * depth) / 12.0 +
                       mw * (zw - zc) * (zw - zc);
    u.line(1, "<link name=\"cup\">");
    u.inertial({s.cup_mass, Vector3d(0.0, 0.0, zc), Vector3d(ixx, ixx, izz).asDiagonal()});
    u.visual_mesh("cup", "cup");
    u.collision("cup_bottom", Vector3d(0.0, 0.0, zb), zero, UrdfWriter::cyl(ro, b));
    // Wall segments: radial thickness = wall, inner faces at the inner radius; their width makes
    // neighbouring outer corners meet, so the ring has no gaps.
    const int nw = s.cup_wall_segments;
    const Vector3d wall(s.cup_wall, 2.0 * ro * std::tan(kPi / nw), depth);
    const double rc = ri + 0.5 * s.cup_wall;
    for (int k = 0; k < nw; ++k) {
      const double t = 2.0 * kPi * k / nw;
      char name[32];
      std::snprintf(name, sizeof name, "cup_wall_%02d", k);
      u.collision(name, Vector3d(rc * std::cos(t), rc * std::sin(t), zw), Vector3d(0.0, 0.0, t),
                  UrdfWriter::box(wall));
    }
    u.line(1, "</link>");
    Mesh m;
    lathe(m, zero, uz, {{0.0, 0.0}, {ro, 0.0}, {ro, top}, {ri, top}, {ri, b}, {0.0, b}},
          s.cup_mesh_segments);
    add_mesh("cup", m);
  }
  u.line(0, "</robot>");

  // Self-check: the result must parse.
  if (!urdf::parseURDF(u.text))
    throw std::runtime_error("internal error: the generated URDF does not parse with urdfdom");

  GeneratedFiles files;
  files.emplace_back("robot/ur10_ridgeback.urdf", u.text);
  for (auto& f : meshes) files.push_back(std::move(f));
  return files;
}

void write_assets(const std::string& out_dir, const GeneratedFiles& files) {
  namespace fs = std::filesystem;
  for (const auto& [rel, content] : files) {
    const fs::path path = fs::path(out_dir) / rel;
    std::error_code ec;
    fs::create_directories(path.parent_path(), ec);
    if (ec) throw std::runtime_error(path.parent_path().string() + ": cannot create directory: " + ec.message());
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.close();
    if (!out) throw std::runtime_error(path.string() + ": cannot write");
  }
}

int run_cli(int argc, char** argv) {
  const char* usage =
      "usage: catchsim_gen_assets --assets DIR [--out DIR]\n"
      "  reads DIR/robot/ur10_ridgeback.json and DIR/robot/links.json, writes\n"
      "  OUT/robot/ur10_ridgeback.urdf and OUT/robot/meshes/*.obj (OUT defaults to DIR)\n";
  std::string assets, out;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      std::cout << usage;
      return 0;
    }
    if ((arg == "--assets" || arg == "--out") && i + 1 < argc) {
      (arg == "--assets" ? assets : out) = argv[++i];
    } else {
      std::cerr << "catchsim_gen_assets: unexpected argument '" << arg << "'\n" << usage;
      return 2;
    }
  }
  if (assets.empty()) {
    std::cerr << "catchsim_gen_assets: --assets DIR is required\n" << usage;
    return 2;
  }
  if (out.empty()) out = assets;
  try {
    const GeneratedFiles files =
        generate_assets(assets + "/robot/ur10_ridgeback.json", assets + "/robot/links.json");
    write_assets(out, files);
    for (const auto& f : files) std::cout << "wrote " << out << "/" << f.first << "\n";
  } catch (const std::exception& e) {
    std::cerr << "catchsim_gen_assets: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace catchsim::assetgen

