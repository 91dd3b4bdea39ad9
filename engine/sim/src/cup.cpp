#include "catchsim/sim/cup.hpp"

#include "catchsim/planners/catch_problem.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

namespace catchsim {
namespace {

Shape shape_of(const CupPiece& p) {
  Shape s;
  s.X_LS = p.X_CP;
  switch (p.type) {
    case CupPiece::Type::Box:
      s.type = ShapeType::Box;
      s.box_size = p.box_size;
      break;
    case CupPiece::Type::Cylinder:
      s.type = ShapeType::Cylinder;
      s.radius = p.radius;
      s.length = p.length;
      break;
    case CupPiece::Type::Hull: {
      s.type = ShapeType::Mesh;
      auto m = std::make_shared<Mesh>();
      for (const Eigen::Vector3d& v : p.hull) m->vertices.push_back(v.cast<float>());
      s.mesh = std::move(m);
      break;
    }
  }
  return s;
}

/// A flat-shaded render mesh: each triangle its own three vertices with the face's normal.
std::shared_ptr<const Mesh> render_mesh(const TriangleMesh& t) {
  auto m = std::make_shared<Mesh>();
  for (const std::array<int, 3>& f : t.faces) {
    const Eigen::Vector3d& a = t.vertices[static_cast<std::size_t>(f[0])];
    const Eigen::Vector3d& b = t.vertices[static_cast<std::size_t>(f[1])];
    const Eigen::Vector3d& c = t.vertices[static_cast<std::size_t>(f[2])];
    const Eigen::Vector3d n = (b - a).cross(c - a);
    if (!(n.norm() > 0.0)) continue;
    for (const Eigen::Vector3d* v : {&a, &b, &c}) {
      m->indices.push_back(static_cast<std::uint32_t>(m->vertices.size()));
      m->vertices.push_back(v->cast<float>());
      m->normals.push_back(n.normalized().cast<float>());
    }
  }
  return m;
}

/// How far the shapes reach: the largest distance from the link's z axis and the largest height.
std::array<double, 2> reach(const std::vector<Shape>& shapes) {
  std::array<double, 2> r{0.0, -INFINITY};
  auto point = [&](const Eigen::Vector3d& p) {
    r[0] = std::max(r[0], std::hypot(p.x(), p.y()));
    r[1] = std::max(r[1], p.z());
  };
  for (const Shape& s : shapes) {
    switch (s.type) {
      case ShapeType::Box:
        for (int i = 0; i < 8; ++i)
          point(s.X_LS * Eigen::Vector3d((i & 1) ? 0.5 : -0.5, (i & 2) ? 0.5 : -0.5, (i & 4) ? 0.5 : -0.5)
                             .cwiseProduct(s.box_size));
        break;
      case ShapeType::Cylinder:
        for (int k = 0; k < 64; ++k)
          for (double z : {-0.5 * s.length, 0.5 * s.length}) {
            const double t = 2.0 * kPi * k / 64;
            point(s.X_LS * Eigen::Vector3d(s.radius * std::cos(t), s.radius * std::sin(t), z));
          }
        break;
      case ShapeType::Sphere: {
        const Eigen::Vector3d c = s.X_LS.translation();
        r[0] = std::max(r[0], std::hypot(c.x(), c.y()) + s.radius);
        r[1] = std::max(r[1], c.z() + s.radius);
        break;
      }
      case ShapeType::Mesh: {
        const Mesh m = s.mesh ? *s.mesh : load_mesh(s.mesh_path);
        for (const Eigen::Vector3f& v : m.vertices) point(s.X_LS * Eigen::Vector3d(v.cast<double>().cwiseProduct(s.mesh_scale)));
        break;
      }
    }
  }
  return r;
}

/// The link's own inertia and the cup's, about their joint centre of mass, in the link frame.
void add_mass(LinkDescription& L, const CupMass& cup) {
  const double m = L.mass + cup.mass;
  const Eigen::Vector3d c0 = L.X_LI.translation();
  const Eigen::Vector3d c = (L.mass * c0 + cup.mass * cup.com) / m;
  auto shifted = [&](double mi, const Eigen::Matrix3d& I, const Eigen::Vector3d& ci) {
    const Eigen::Vector3d d = ci - c;
    return Eigen::Matrix3d(I + mi * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose()));
  };
  const Eigen::Matrix3d R0 = L.X_LI.linear();
  L.inertia = shifted(L.mass, R0 * L.inertia * R0.transpose(), c0) + shifted(cup.mass, cup.inertia, cup.com);
  L.mass = m;
  L.X_LI = Eigen::Isometry3d::Identity();
  L.X_LI.translation() = c;
}

}  // namespace

void CupDescription::fields(fields::Archive& a) {
  shape.fields(a);
  bool has_surface = true;
  a.nested("surface", [&](fields::Archive& s) { surface.fields(s); },
           a.reading_whole() ? fields::Need::Optional : fields::Need::Required, &has_surface);
}

void CupDescription::validate(double ball_radius) const {
  shape.validate(ball_radius, "trial", "cup");
  fields::validate([this](fields::Archive& a) { a.object("cup.surface", const_cast<SurfaceContact&>(surface)); }, "trial");
  try {
    surface.validate("cup.surface");
  } catch (const InputError& e) {
    throw e.within("trial: ");
  }
}

CupDescription load_cup(const std::string& path) {
  const CupFile f = load_cup_file(path);
  CupDescription c;
  c.shape = f.shape;
  c.surface.material = f.material;
  return c;
}

RobotDescription with_cup(const RobotDescription& d, const CupDescription& cup, const std::string& link) {
  RobotDescription out = d;
  const int li = out.link_index(link);
  if (li < 0) throw InputError(d.source + ": no link named '" + link + "' to carry the cup (world.cup_link)");
  LinkDescription& L = out.links[static_cast<std::size_t>(li)];
  L.surface = cup.surface;
  if (cup.shape.kind == CupKind::Urdf) return out;
  std::vector<Shape> shapes;
  for (const CupPiece& p : cup.shape.pieces()) shapes.push_back(shape_of(p));
  if (!L.collisions.empty()) {
    const std::array<double, 2> urdf = reach(L.collisions), built = reach(shapes);
    if (std::abs(urdf[0] - built[0]) > 0.002 || std::abs(urdf[1] - built[1]) > 0.002)
      throw InputError(d.source + ": link '" + link + "': its collision shapes reach " + format_value(urdf[0]) +
                       " m from the axis and " + format_value(urdf[1]) + " m up it, but the cup described (trial.cup, " +
                       to_string(cup.shape.kind) + ") reaches " + format_value(built[0]) + " m and " +
                       format_value(built[1]) +
                       " m. The cup is built from its description: leave the URDF's cup link without collision "
                       "shapes, describe the same cup, or set trial.cup.kind to urdf");
  }
  L.collisions = std::move(shapes);
  Shape visual;
  visual.type = ShapeType::Mesh;
  visual.mesh = render_mesh(cup.shape.mesh(CupShape::kMeshSegments));
  visual.rgba = cup.shape.kind == CupKind::LinedCup ? Eigen::Vector4d(0.9, 0.45, 0.1, 1.0)
                                                   : Eigen::Vector4d(0.55, 0.75, 0.9, 1.0);
  L.visuals = {visual};
  add_mass(L, cup.shape.mass_properties());
  return out;
}

double CupDescription::retention_speed(double ball_radius) const {
  const std::vector<ProfilePoint> p = shape.inner_profile();
  if (shape.kind == CupKind::Urdf || p.empty()) return std::numeric_limits<double>::infinity();
  double seat = p.front()[1] + ball_radius;
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    if (p[i][0] >= ball_radius) break;
    if (p[i + 1][0] < ball_radius) continue;
    const double s = (ball_radius - p[i][0]) / (p[i + 1][0] - p[i][0]);
    seat = p[i][1] + s * (p[i + 1][1] - p[i][1]);
    break;
  }
  const double depth = std::max(shape.rim - seat, 0.0);
  // The restitution falls with speed: a few fixed-point steps from the reference speed's.
  double speed = std::numeric_limits<double>::infinity();
  double e = surface.restitution_at(surface.reference_speed);
  for (int k = 0; k < 20 && e > 0.0; ++k) {
    speed = catchsim::retention_speed(depth, e);
    e = surface.restitution_at(speed);
  }
  return e > 0.0 ? catchsim::retention_speed(depth, e) : std::numeric_limits<double>::infinity();
}

}  // namespace catchsim
