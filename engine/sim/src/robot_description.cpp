#include "catchsim/sim/robot_description.hpp"

#include "catchsim/core/fields.hpp"

#include "catchsim/sim/mesh.hpp"
#include "catchsim/robot/types.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

namespace catchsim {
namespace {

/// urdfdom reports what it rejects through console_bridge; collect it for the error message.
class CollectMessages : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages += (messages.empty() ? "" : "; ") + text;
  }
  std::string messages;
};

std::mutex g_parse_mutex;  // console_bridge's handler is process-wide

std::string fmt(double v) { return format_value(v); }

Eigen::Isometry3d to_isometry(const urdf::Pose& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  X.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).toRotationMatrix();
  return X;
}

class Validator {
 public:
  explicit Validator(std::string file) : file_(std::move(file)) {}
  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw InputError(file_ + ": " + where + ": " + what);
  }
  void finite(const std::string& where, const char* field, double v) const {
    if (!std::isfinite(v)) fail(where, std::string(field) + " must be finite, got " + fmt(v));
  }
  void pose(const std::string& where, const char* field, const urdf::Pose& p) const {
    const double xyz[] = {p.position.x, p.position.y, p.position.z};
    const double q[] = {p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w};
    for (double v : xyz) finite(where, (std::string(field) + " xyz").c_str(), v);
    for (double v : q) finite(where, (std::string(field) + " rpy").c_str(), v);
  }
  void positive(const std::string& where, const char* field, double v) const {
    if (!std::isfinite(v) || !(v > 0.0)) fail(where, std::string(field) + " must be finite and > 0, got " + fmt(v));
  }

 private:
  std::string file_;
};

Shape read_geometry(const Validator& val, const std::string& where, const urdf::GeometrySharedPtr& g,
                    const urdf::Pose& origin, const std::filesystem::path& dir) {
  if (!g) val.fail(where, "geometry missing");
  val.pose(where, "origin", origin);
  Shape s;
  s.X_LS = to_isometry(origin);
  switch (g->type) {
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(*g);
      s.type = ShapeType::Box;
      val.positive(where, "box size x", b.dim.x);
      val.positive(where, "box size y", b.dim.y);
      val.positive(where, "box size z", b.dim.z);
      s.box_size = Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z);
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(*g);
      s.type = ShapeType::Cylinder;
      val.positive(where, "cylinder radius", c.radius);
      val.positive(where, "cylinder length", c.length);
      s.radius = c.radius;
      s.length = c.length;
      break;
    }
    case urdf::Geometry::SPHERE: {
      const auto& sp = static_cast<const urdf::Sphere&>(*g);
      s.type = ShapeType::Sphere;
      val.positive(where, "sphere radius", sp.radius);
      s.radius = sp.radius;
      break;
    }
    case urdf::Geometry::MESH: {
      const auto& m = static_cast<const urdf::Mesh&>(*g);
      s.type = ShapeType::Mesh;
      if (m.filename.rfind("package://", 0) == 0)
        val.fail(where, "mesh '" + m.filename + "': package:// paths are not resolved; use a path relative to the URDF");
      val.positive(where, "mesh scale x", m.scale.x);
      val.positive(where, "mesh scale y", m.scale.y);
      val.positive(where, "mesh scale z", m.scale.z);
      std::filesystem::path p = m.filename;
      if (p.is_relative()) p = dir / p;
      s.mesh_path = p.lexically_normal().string();
      s.mesh_scale = Eigen::Vector3d(m.scale.x, m.scale.y, m.scale.z);
      try {
        load_mesh(s.mesh_path);
      } catch (const InputError& e) {
        val.fail(where, std::string("mesh: ") + e.what());
      }
      break;
    }
  }
  return s;
}

void validate_inertia(const Validator& val, const std::string& where, const Eigen::Matrix3d& I) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) val.finite(where, "inertia", I(r, c));
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(I);
  const Eigen::Vector3d m = eig.eigenvalues();
  if (!(m.minCoeff() > 0.0))
    val.fail(where, "inertia is not positive definite (principal moments " + fmt(m[0]) + ", " + fmt(m[1]) +
                        ", " + fmt(m[2]) + ")");
  const double tol = 1e-9 * m.sum();
  for (int i = 0; i < 3; ++i)
    if (m[i] > m[(i + 1) % 3] + m[(i + 2) % 3] + tol)
      val.fail(where, "inertia violates the triangle inequality (principal moments " + fmt(m[0]) + ", " +
                          fmt(m[1]) + ", " + fmt(m[2]) + ")");
}

}  // namespace

int RobotDescription::link_index(const std::string& name) const {
  for (std::size_t i = 0; i < links.size(); ++i)
    if (links[i].name == name) return static_cast<int>(i);
  return -1;
}

int RobotDescription::joint_index(const std::string& name) const {
  for (std::size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == name) return static_cast<int>(i);
  return -1;
}

namespace {

/// urdfdom reads a number beyond double range (1e999) as 0 without a word; find such numbers first.
void reject_out_of_range_numbers(const std::string& xml, const std::string& path) {
  int line = 1;
  for (std::size_t i = 0; i < xml.size(); ++i) {
    if (xml[i] == '\n') ++line;
    const bool starts = std::isdigit(static_cast<unsigned char>(xml[i])) &&
                        (i == 0 || !(std::isalnum(static_cast<unsigned char>(xml[i - 1])) || xml[i - 1] == '.' ||
                                     xml[i - 1] == '_'));
    if (!starts) continue;
    std::size_t j = i;
    while (j < xml.size() && (std::isdigit(static_cast<unsigned char>(xml[j])) || xml[j] == '.')) ++j;
    if (j + 1 < xml.size() && (xml[j] == 'e' || xml[j] == 'E')) {
      std::size_t k = j + 1;
      if (k < xml.size() && (xml[k] == '+' || xml[k] == '-')) ++k;
      if (k < xml.size() && std::isdigit(static_cast<unsigned char>(xml[k]))) {
        while (k < xml.size() && std::isdigit(static_cast<unsigned char>(xml[k]))) ++k;
        const std::string token = xml.substr(i, k - i);
        if (!std::isfinite(std::strtod(token.c_str(), nullptr)))
          throw InputError(path + ": line " + std::to_string(line) + ": number " + token + " is beyond double range");
        i = k - 1;
        continue;
      }
    }
    i = j - 1;
  }
}

}  // namespace

RobotDescription load_robot_description(const std::string& path, const DescriptionLimits& limits) {
  // Through the one opener: a FIFO or a device is refused, and the cap holds before a byte is read.
  const std::string xml = fields::read_file(path, "URDF", limits.max_file_bytes);
  return parse_robot_description(xml, path, std::filesystem::path(path).parent_path().string(), limits);
}

namespace {

/// urdfdom's model of `xml`, or an InputError with what urdfdom reported.
urdf::ModelInterfaceSharedPtr parse_urdf(const std::string& xml, const std::string& path,
                                         const DescriptionLimits& limits) {
  if (xml.size() > limits.max_file_bytes)
    throw InputError(path + ": URDF is " + std::to_string(xml.size()) + " bytes, over the cap of " +
                     std::to_string(limits.max_file_bytes));
  reject_out_of_range_numbers(xml, path);
  urdf::ModelInterfaceSharedPtr model;
  std::string messages;
  {
    const std::lock_guard<std::mutex> lock(g_parse_mutex);
    CollectMessages collect;
    console_bridge::useOutputHandler(&collect);
    model = urdf::parseURDF(xml);
    console_bridge::restorePreviousOutputHandler();
    messages = collect.messages;
  }
  if (!model) throw InputError(path + ": not a valid URDF" + (messages.empty() ? "" : ": " + messages));
  return model;
}

void read_inertial(const Validator& val, const std::string& where, const urdf::Link& link, LinkDescription& L) {
  // A frame on a fixed joint (a tool flange) may have no mass: it adds none to its parent.
  if (!link.inertial && link.parent_joint && link.parent_joint->type == urdf::Joint::FIXED) return;
  if (!link.inertial) val.fail(where, "has no <inertial> (every link on a moving joint needs mass)");
  const urdf::Inertial& in_ = *link.inertial;
  val.pose(where, "inertial origin", in_.origin);
  val.positive(where, "mass", in_.mass);
  L.mass = in_.mass;
  L.X_LI = to_isometry(in_.origin);
  L.inertia << in_.ixx, in_.ixy, in_.ixz, in_.ixy, in_.iyy, in_.iyz, in_.ixz, in_.iyz, in_.izz;
  validate_inertia(val, where, L.inertia);
}

void read_shapes(const Validator& val, const std::string& where, const urdf::Link& link,
                 const std::filesystem::path& dir, LinkDescription& L) {
  for (std::size_t k = 0; k < link.collision_array.size(); ++k) {
    const auto& c = link.collision_array[k];
    L.collisions.push_back(read_geometry(val, where + " collision " + std::to_string(k), c->geometry, c->origin, dir));
  }
  for (std::size_t k = 0; k < link.visual_array.size(); ++k) {
    const auto& v = link.visual_array[k];
    Shape s = read_geometry(val, where + " visual " + std::to_string(k), v->geometry, v->origin, dir);
    if (v->material) s.rgba = Eigen::Vector4d(v->material->color.r, v->material->color.g, v->material->color.b, v->material->color.a);
    L.visuals.push_back(s);
  }
}

/// The axis and limits of a revolute or prismatic joint.
void read_joint_motion(const Validator& val, const std::string& jw, const urdf::Joint& j, JointDescription& J) {
  const Eigen::Vector3d axis(j.axis.x, j.axis.y, j.axis.z);
  for (int i = 0; i < 3; ++i) val.finite(jw, "axis", axis[i]);
  if (!(axis.norm() > 1e-9)) val.fail(jw, "axis must be non-zero");
  J.axis = axis.normalized();
  if (!j.limits) val.fail(jw, "has no <limit>");
  val.finite(jw, "limit lower", j.limits->lower);
  val.finite(jw, "limit upper", j.limits->upper);
  if (!(j.limits->lower < j.limits->upper))
    val.fail(jw, "limit lower must be < upper, got " + fmt(j.limits->lower) + " >= " + fmt(j.limits->upper));
  val.positive(jw, "limit velocity", j.limits->velocity);
  val.positive(jw, "limit effort", j.limits->effort);
  J.lower = j.limits->lower;
  J.upper = j.limits->upper;
  J.velocity = j.limits->velocity;
  J.effort = j.limits->effort;
}

/// The joint above the link that `d` gets next; its parent link must be in `d` already.
JointDescription read_joint(const Validator& val, const urdf::Joint& j, const RobotDescription& d) {
  const std::string jw = "joint '" + j.name + "'";
  JointDescription J;
  J.name = j.name;
  J.parent_link = d.link_index(j.parent_link_name);
  J.child_link = static_cast<int>(d.links.size());
  val.pose(jw, "origin", j.parent_to_joint_origin_transform);
  J.X_PJ = to_isometry(j.parent_to_joint_origin_transform);
  switch (j.type) {
    case urdf::Joint::REVOLUTE: J.kind = JointKind::Revolute; break;
    case urdf::Joint::PRISMATIC: J.kind = JointKind::Prismatic; break;
    case urdf::Joint::FIXED: J.kind = JointKind::Fixed; break;
    default: val.fail(jw, "unsupported joint type (supported: revolute, prismatic, fixed)");
  }
  if (J.kind != JointKind::Fixed) read_joint_motion(val, jw, j, J);
  return J;
}

/// Appends `link` and the joint above it (none for the first, the root) to `d`.
void add_link(const Validator& val, const urdf::Link& link, const std::filesystem::path& dir, RobotDescription& d) {
  const std::string where = "link '" + link.name + "'";
  LinkDescription L;
  L.name = link.name;
  const bool is_root = d.links.empty();
  if (!is_root) read_inertial(val, where, link, L);
  read_shapes(val, where, link, dir, L);
  if (!is_root) {
    const JointDescription J = read_joint(val, *link.parent_joint, d);
    L.parent_joint = static_cast<int>(d.joints.size());
    d.joints.push_back(J);
  }
  d.links.push_back(std::move(L));
}

/// Adds every link reachable from the root to `d`, breadth-first so that every parent precedes its
/// children. A link reached twice closes a loop (urdfdom accepts some loops and lists the link as a
/// child twice over).
void add_links_in_tree_order(const Validator& val, const urdf::LinkConstSharedPtr& root,
                             const std::filesystem::path& dir, RobotDescription& d) {
  std::deque<urdf::LinkConstSharedPtr> queue{root};
  std::set<std::string> reached{root->name};
  while (!queue.empty()) {
    const urdf::LinkConstSharedPtr link = queue.front();
    queue.pop_front();
    add_link(val, *link, dir, d);
    for (const urdf::LinkSharedPtr& child : link->child_links) {
      if (!reached.insert(child->name).second)
        val.fail("link '" + child->name + "'", "is reached twice from the root: the joints form a loop");
      queue.push_back(child);
    }
  }
}

}  // namespace

RobotDescription parse_robot_description(const std::string& xml, const std::string& path, const std::string& mesh_dir,
                                         const DescriptionLimits& limits) {
  const urdf::ModelInterfaceSharedPtr model = parse_urdf(xml, path, limits);
  const Validator val(path);
  RobotDescription d;
  d.source = path;
  d.urdf = xml;
  const urdf::LinkConstSharedPtr root = model->getRoot();
  if (!root) val.fail("robot", "no root link");
  if (model->links_.size() > limits.max_links)
    val.fail("robot", std::to_string(model->links_.size()) + " links, over the cap of " +
                          std::to_string(limits.max_links));
  add_links_in_tree_order(val, root, std::filesystem::path(mesh_dir), d);
  if (d.links.size() != model->links_.size())
    val.fail("robot", "only " + std::to_string(d.links.size()) + " of " + std::to_string(model->links_.size()) +
                          " links are reachable from the root '" + root->name + "'");
  return d;
}

}  // namespace catchsim
