#include "catchsim/robot/types.hpp"
#include "catchsim/robot/cup.hpp"

#include <algorithm>
#include <cmath>

namespace catchsim {
namespace {

using Eigen::Vector3d;

/// A point of a profile placed around the axis at angle t, at the radius that puts a flat
/// piece's face through the profile's radius at the middle of its sector (the pieces then
/// circumscribe the round cup, as the wall boxes do).
Vector3d around(const ProfilePoint& rz, double t, double scale) {
  return Vector3d(scale * rz[0] * std::cos(t), scale * rz[0] * std::sin(t), rz[1]);
}

/// n boxes making the wall between heights z0 and z1: radial thickness `wall`, inner faces at
/// radius ri, each as wide as makes neighbouring outer corners meet, so the ring has no gaps.
void wall_boxes(std::vector<CupPiece>& out, double ri, double wall, double z0, double z1, int n) {
  const double ro = ri + wall, rc = ri + 0.5 * wall;
  const Vector3d size(wall, 2.0 * ro * std::tan(kPi / n), z1 - z0);
  for (int k = 0; k < n; ++k) {
    const double t = 2.0 * kPi * k / n;
    CupPiece p;
    p.type = CupPiece::Type::Box;
    p.X_CP = Eigen::Translation3d(rc * std::cos(t), rc * std::sin(t), 0.5 * (z0 + z1)) *
             Eigen::AngleAxisd(t, Vector3d::UnitZ());
    p.box_size = size;
    p.volume = size.prod();
    out.push_back(p);
  }
}

/// A solid disc (the base, or the capped neck) from z0 to z1.
CupPiece disc(double r, double z0, double z1) {
  CupPiece p;
  p.type = CupPiece::Type::Cylinder;
  p.X_CP = Eigen::Translation3d(0.0, 0.0, 0.5 * (z0 + z1)) * Eigen::Isometry3d::Identity();
  p.radius = r;
  p.length = z1 - z0;
  p.volume = kPi * r * r * p.length;
  return p;
}

}  // namespace

int TriangleMesh::add(const Vector3d& p) {
  vertices.push_back(p);
  return static_cast<int>(vertices.size()) - 1;
}

Eigen::Matrix3d cylinder_inertia(double m, double r, double l, const Vector3d& u) {
  const double across = m * (3.0 * r * r + l * l) / 12.0;
  const double along = m * r * r / 2.0;
  const Eigen::Matrix3d uu = u * u.transpose();
  return across * (Eigen::Matrix3d::Identity() - uu) + along * uu;
}

Eigen::Matrix3d box_inertia(double m, const Vector3d& s) {
  return Vector3d(m * (s.y() * s.y() + s.z() * s.z()) / 12.0, m * (s.x() * s.x() + s.z() * s.z()) / 12.0,
                  m * (s.x() * s.x() + s.y() * s.y()) / 12.0)
      .asDiagonal();
}

void lathe(TriangleMesh& m, const Vector3d& origin, const Vector3d& axis, const std::vector<ProfilePoint>& profile,
           int segments) {
  const Vector3d u = axis.normalized();
  const Vector3d ref = std::abs(u.x()) < 0.9 ? Vector3d::UnitX() : Vector3d::UnitY();
  const Vector3d e1 = u.cross(ref).cross(u).normalized();
  const Vector3d e2 = u.cross(e1);
  std::vector<std::vector<int>> rings;
  for (const ProfilePoint& rz : profile) {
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
    const std::vector<int>& a = rings[j];
    const std::vector<int>& b = rings[j + 1];
    auto at = [](const std::vector<int>& r, int i) { return r.size() == 1 ? r[0] : r[static_cast<std::size_t>(i)]; };
    for (int k = 0; k < segments; ++k) {
      const int k1 = (k + 1) % segments;
      if (a.size() > 1) m.faces.push_back({at(a, k), at(a, k1), at(b, k1)});
      if (b.size() > 1) m.faces.push_back({at(a, k), at(b, k1), at(b, k)});
    }
  }
}

const char* to_string(CupKind kind) {
  switch (kind) {
    case CupKind::Urdf: return "urdf";
    case CupKind::LinedCup: return "lined_cup";
    case CupKind::BottleBottom: return "bottle_bottom";
    case CupKind::BottleTop: return "bottle_top";
  }
  return "unknown";
}

std::vector<ProfilePoint> CupShape::inner_profile() const {
  if (kind != CupKind::BottleTop) return {{inner_radius, bottom}, {inner_radius, rim}};
  const double z1 = bottom + neck_length, z2 = z1 + shoulder_length;
  return {{neck_radius, bottom}, {neck_radius, z1}, {inner_radius, z2}, {inner_radius, rim}};
}

double CupShape::inner_radius_at(double z) const {
  if (!(z > bottom && z < rim)) return 0.0;
  const std::vector<ProfilePoint> p = inner_profile();
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    if (z > p[i + 1][1]) continue;
    const double s = (z - p[i][1]) / (p[i + 1][1] - p[i][1]);
    return p[i][0] + s * (p[i + 1][0] - p[i][0]);
  }
  return inner_radius;
}

bool CupShape::inside(const Vector3d& p_C) const {
  return std::hypot(p_C.x(), p_C.y()) < inner_radius_at(p_C.z());
}

std::vector<ProfilePoint> CupShape::section() const {
  const double ri = inner_radius, ro = outer_radius();
  if (kind != CupKind::BottleTop) return {{0.0, 0.0}, {ro, 0.0}, {ro, rim}, {ri, rim}, {ri, bottom}, {0.0, bottom}};
  const double z1 = bottom + neck_length, z2 = z1 + shoulder_length, rn = neck_radius;
  return {{0.0, 0.0}, {rn + wall, 0.0}, {rn + wall, z1}, {ro, z2},     {ro, rim},
          {ri, rim},  {ri, z2},         {rn, z1},        {rn, bottom}, {0.0, bottom}};
}

std::vector<CupPiece> CupShape::pieces() const {
  std::vector<CupPiece> out;
  switch (kind) {
    case CupKind::Urdf: break;
    case CupKind::LinedCup:
    case CupKind::BottleBottom:
      out.push_back(disc(outer_radius(), 0.0, bottom));
      wall_boxes(out, inner_radius, wall, bottom, rim, segments);
      break;
    case CupKind::BottleTop: {
      const double z1 = bottom + neck_length, z2 = z1 + shoulder_length;
      // The neck and its cap as one solid: no ball passes its bore.
      out.push_back(disc(neck_radius + wall, 0.0, z1));
      // The shoulder: per sector, the hull of the wall's cross-section at the sector's two edges.
      const ProfilePoint quad[4] = {{neck_radius, z1}, {inner_radius, z2}, {inner_radius + wall, z2},
                                    {neck_radius + wall, z1}};
      const double half = kPi / segments, scale = 1.0 / std::cos(half);
      for (int k = 0; k < segments; ++k) {
        const double t = 2.0 * kPi * k / segments;
        CupPiece p;
        p.type = CupPiece::Type::Hull;
        const double r_mid = 0.5 * (neck_radius + inner_radius + wall);
        p.X_CP = Eigen::Translation3d(r_mid * std::cos(t), r_mid * std::sin(t), 0.5 * (z1 + z2)) *
                 Eigen::Isometry3d::Identity();
        for (const ProfilePoint& q : quad)
          for (double edge : {t - half, t + half}) p.hull.push_back(p.X_CP.inverse() * around(q, edge, scale));
        // The cross-section is a parallelogram of area wall x (z2 - z1), swept through its sector.
        p.volume = wall * shoulder_length * 2.0 * half * r_mid;
        out.push_back(p);
      }
      wall_boxes(out, inner_radius, wall, z2, rim, segments);
      break;
    }
  }
  return out;
}

CupMass CupShape::mass_properties() const {
  const std::vector<CupPiece> ps = pieces();
  CupMass m;
  double volume = 0.0;
  for (const CupPiece& p : ps) volume += p.volume;
  if (!(volume > 0.0)) return m;
  m.mass = mass;
  for (const CupPiece& p : ps) m.com += (mass * p.volume / volume) * p.X_CP.translation();
  m.com /= mass;
  for (const CupPiece& p : ps) {
    const double mi = mass * p.volume / volume;
    const Eigen::Matrix3d R = p.X_CP.linear();
    Eigen::Matrix3d own = Eigen::Matrix3d::Zero();
    if (p.type == CupPiece::Type::Box) own = R * box_inertia(mi, p.box_size) * R.transpose();
    if (p.type == CupPiece::Type::Cylinder) own = cylinder_inertia(mi, p.radius, p.length, R.col(2));
    const Vector3d d = p.X_CP.translation() - m.com;
    m.inertia += own + mi * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  return m;
}

TriangleMesh CupShape::mesh(int segments_around) const {
  TriangleMesh m;
  lathe(m, Vector3d::Zero(), Vector3d::UnitZ(), section(), segments_around);
  return m;
}

void CupShape::fields(fields::Archive& a) {
  // A recording made before cups were described had its cup in the URDF.
  if (a.reading_whole()) kind = CupKind::Urdf;
  a.enumeration("kind", kind,
                {{"urdf", CupKind::Urdf},
                 {"lined_cup", CupKind::LinedCup},
                 {"bottle_bottom", CupKind::BottleBottom},
                 {"bottle_top", CupKind::BottleTop}},
                fields::Need::Optional);
  a.number("inner_radius", inner_radius, fields::above_up_to(0.0, 0.5));
  a.number("bottom", bottom, fields::closed(-0.5, 0.5));
  a.number("rim", rim, fields::closed(-0.5, 0.5));
  static const char* const kBuilt[] = {"wall", "segments", "mass"};
  static const char* const kNeck[] = {"neck_radius", "neck_length", "shoulder_length"};
  if (kind == CupKind::Urdf) {
    for (const char* k : kBuilt) a.refuse(k, "a cup of kind urdf is the URDF's; its shape is not built from here");
  } else {
    a.number("wall", wall, fields::closed(0.001, 0.05));
    a.integer("segments", segments, 8, 128);
    a.number("mass", mass, fields::above_up_to(0.0, 10.0));
  }
  if (kind == CupKind::BottleTop) {
    a.number("neck_radius", neck_radius, fields::above_up_to(0.0, 0.5));
    a.number("neck_length", neck_length, fields::above_up_to(0.0, 0.5));
    a.number("shoulder_length", shoulder_length, fields::above_up_to(0.0, 0.5));
  } else {
    for (const char* k : kNeck) a.refuse(k, "only a cup of kind bottle_top has a neck and a shoulder");
  }
}

void CupFile::fields(fields::Archive& a) {
  a.text("comment", comment, fields::Need::Optional);
  a.text("name", name, fields::Need::Optional);
  a.text("material", material);
  shape.fields(a);
}

CupFile load_cup_file(const std::string& path) {
  CupFile f;
  fields::from_json(fields::read_file(path, "cup description", 1u << 20), path, f);
  if (f.shape.kind == CupKind::Urdf)
    throw InputError(path + ": kind: a cup file describes a cup to build (lined_cup, bottle_bottom or bottle_top)");
  return f;
}

void CupShape::validate(double ball_radius, const std::string& what, const std::string& prefix) const {
  const fields::FieldList mine = [this](fields::Archive& a) { const_cast<CupShape*>(this)->fields(a); };
  fields::validate(prefix.empty() ? mine : [&](fields::Archive& a) { a.nested(prefix, mine); }, what);
  auto fail = [&](const std::string& field, const std::string& why) {
    const std::string path = (prefix.empty() ? "" : prefix + ".") + field;
    throw InputError(what + ": " + path + ": " + why, path);
  };
  if (!(rim > bottom)) fail("rim", "must be above the bottom (" + format_value(bottom) + "), got " + format_value(rim));
  if (!(inner_radius > ball_radius))
    fail("inner_radius", format_value(inner_radius) + " m leaves no room for the ball (radius " +
                             format_value(ball_radius) + " m): it cannot enter the cup");
  if (kind == CupKind::Urdf) return;
  if (!(bottom > 0.0)) fail("bottom", "the base (or cap) must have a thickness, got " + format_value(bottom));
  if (kind != CupKind::BottleTop) return;
  if (!(neck_radius < inner_radius))
    fail("neck_radius", "must be below inner_radius (" + format_value(inner_radius) + "), got " +
                            format_value(neck_radius));
  const double top = bottom + neck_length + shoulder_length;
  if (!(top < rim))
    fail("rim", "must be above the shoulder's top (bottom + neck_length + shoulder_length = " + format_value(top) +
                    "), got " + format_value(rim));
}

}  // namespace catchsim
