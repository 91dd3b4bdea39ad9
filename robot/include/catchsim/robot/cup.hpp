#pragma once
/// The cup on the robot's flange, as a shape: what its description (assets/cups/) says, and what
/// follows from it alone (its inside, its wall's cross-section, its collision pieces, its mass
/// properties, a triangle mesh). The simulator builds the cup from this; so does the asset
/// generator's mesh. In the cup's frame: axis +z, the open end up, the flange at z = 0.

#include "catchsim/core/fields.hpp"

#include <Eigen/Geometry>

#include <array>
#include <string>
#include <vector>

namespace catchsim {

enum class CupKind {
  Urdf,          ///< the URDF's cup link carries the cup; the description only says where its inside is
  LinedCup,      ///< a cylinder with a flat base (the lining is its material)
  BottleBottom,  ///< the bottom half of a bottle, held by its side: an open cylinder on its base
  BottleTop,     ///< the top half, held by its capped neck: the shoulder narrows to the neck
};

/// A point (radius, height) of a profile in the cup's meridian half-plane.
using ProfilePoint = std::array<double, 2>;

/// One convex collision piece of the cup, in the cup frame.
struct CupPiece {
  enum class Type { Box, Cylinder, Hull };
  Type type = Type::Box;
  Eigen::Isometry3d X_CP = Eigen::Isometry3d::Identity();  ///< pose of the piece in the cup frame
  Eigen::Vector3d box_size = Eigen::Vector3d::Zero();      ///< full extents
  double radius = 0.0, length = 0.0;                       ///< a cylinder along its z
  std::vector<Eigen::Vector3d> hull;                       ///< a hull's points, in the piece frame
  double volume = 0.0;
};

/// Mass, centre of mass and inertia about it, in the cup frame.
struct CupMass {
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
};

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> faces;  ///< counter-clockwise seen from outside
  int add(const Eigen::Vector3d& p);
};

/// Solid cylinder of radius r and length l with its axis along the unit vector u, about its centre.
Eigen::Matrix3d cylinder_inertia(double m, double r, double l, const Eigen::Vector3d& u);
/// Solid box of full extents s along its axes, about its centre.
Eigen::Matrix3d box_inertia(double m, const Eigen::Vector3d& s);

/// Surface of revolution about `axis` through `origin`: profile points are (radius, height along
/// the axis). Outward normals lie to the right of the profile's direction of travel in the
/// (radius, height) plane; a point with radius 0 becomes a single apex vertex.
void lathe(TriangleMesh& m, const Eigen::Vector3d& origin, const Eigen::Vector3d& axis,
           const std::vector<ProfilePoint>& profile, int segments);

struct CupShape {
  CupKind kind = CupKind::LinedCup;
  double inner_radius = 0.05;  ///< of the cylindrical body, m
  double bottom = 0.005;       ///< the inside starts this far up the axis (the base's or the cap's face)
  double rim = 0.105;          ///< the open end
  double wall = 0.005;         ///< thickness of the collision wall
  int segments = 16;           ///< flat wall pieces around the axis
  double mass = 0.1;           ///< kg
  double neck_radius = 0.01087;    ///< bottle_top: the neck's bore
  double neck_length = 0.021;      ///< bottle_top: from the cap's face to the shoulder
  double shoulder_length = 0.07;   ///< bottle_top: the shoulder's axial length

  /// The inside's radius at height z (0 where the cup has no inside).
  double inner_radius_at(double z) const;
  /// Whether a point (the ball's centre) is within the inside: between the bottom and the rim,
  /// and closer to the axis than the inside's radius there.
  bool inside(const Eigen::Vector3d& p_C) const;
  /// The body's outer radius (inner radius and wall).
  double outer_radius() const { return inner_radius + wall; }
  /// The inside's profile from its lowest point up to the rim.
  std::vector<ProfilePoint> inner_profile() const;
  /// The wall's closed cross-section in the meridian half-plane, outside first (for lathe()).
  std::vector<ProfilePoint> section() const;
  /// The convex pieces the physics collides the ball with (none for Urdf).
  std::vector<CupPiece> pieces() const;
  /// The pieces as uniform solids of the cup's mass (hull pieces as point masses at their centres).
  CupMass mass_properties() const;
  /// The cup as a triangle mesh, `segments_around` facets around its axis.
  TriangleMesh mesh(int segments_around) const;

  /// Facets around the axis of the cup's mesh (the picture; the physics has `segments`).
  static constexpr int kMeshSegments = 32;

  /// The shape's fields, at the level of the struct that holds them (trial.cup).
  void fields(fields::Archive& a);
  /// The fields' ranges, and that the cup has an inside a ball of `ball_radius` can enter;
  /// InputError "what: prefix.field: ..." (what: the file or "trial"; prefix: where it sits, or "").
  void validate(double ball_radius, const std::string& what, const std::string& prefix = "") const;
};

const char* to_string(CupKind kind);

/// A cup file (assets/cups/NAME.json): the shape, and the material of its surface (the pair
/// table's name for it).
struct CupFile {
  std::string comment, name, material;
  CupShape shape;
  void fields(fields::Archive& a);
};
/// Reads a cup file: InputError naming the file, field and value; a cup file describes a cup to
/// build (not of kind urdf).
CupFile load_cup_file(const std::string& path);

}  // namespace catchsim
