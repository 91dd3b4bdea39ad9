#pragma once
/// How the ball meets each surface of the world: one set of properties per (ball material,
/// surface material) pair, from the pair table (assets/contact/pairs.json), applied to every
/// contact of the ball in place of Bullet's product of the two bodies' restitutions and frictions.

#include "catchsim/core/fields.hpp"

#include <string>
#include <vector>

namespace catchsim {

/// The ball against one surface. Restitution is Newton's: the normal separation speed over the
/// normal approach speed at the contact, and falls linearly with the approach speed where the
/// data give a slope (a tennis ball's does, Cross 1999).
struct SurfaceContact {
  std::string material;          ///< the surface's material, as the pair table names it
  double restitution = 0.0;      ///< at reference_speed
  double reference_speed = 1.0;  ///< m/s
  double restitution_slope = 0.0;  ///< per m/s of approach speed
  double friction = 0.0;         ///< Coulomb's sliding friction coefficient

  /// clamp(restitution + restitution_slope (speed - reference_speed), 0, 1).
  double restitution_at(double approach_speed) const;
  void fields(fields::Archive& a);
  /// InputError (naming `where`'s restitution_slope) when the line rises above 1 at any approach
  /// speed from 0 to kMaxApproachSpeed: the clamp would hide a bounce that gains energy.
  /// `where` is the surface's path ("world.floor"), which an error names and carries as its field.
  void validate(const std::string& where) const;
  static constexpr double kMaxApproachSpeed = 100.0;  ///< m/s: the fastest a throw may release the ball
};

/// Before the pair table, Bullet multiplied the ball's restitution and friction by the body's
/// (friction capped at 10, as Bullet caps it): what a ball file without a material, and a
/// recording made before the pair table, still get.
SurfaceContact product_rule(double ball_restitution, double ball_friction, double body_restitution,
                            double body_friction);

/// The bodies' restitution and friction before the pair table, which Bullet multiplied by the
/// ball's: the floor, the robot's links, and the lined cup's lining.
struct LegacyBodies {
  static constexpr double kBallRestitution = 0.7, kBallFriction = 0.6;  ///< the former assets/ball.json's
  static constexpr double kFloorRestitution = 0.5, kFloorFriction = 0.8;
  static constexpr double kLinkRestitution = 0.3, kLinkFriction = 0.8;
  static constexpr double kLiningRestitution = 0.05, kLiningFriction = 1.0;
};

/// One row of the pair table.
struct ContactPair {
  std::string ball;     ///< the ball's material
  std::string surface;  ///< the surface's material
  SurfaceContact contact;
  std::string source;   ///< where each number comes from, or "assumed, range ..."
  void fields(fields::Archive& a);
};

struct PairTable {
  std::string path;
  std::string comment;
  std::vector<ContactPair> pairs;
  void fields(fields::Archive& a);

  /// The ball's properties against a surface; InputError naming the table and both materials
  /// when it has no such pair.
  SurfaceContact find(const std::string& ball_material, const std::string& surface_material) const;
};

/// Reads and checks a pair table: restitution in [0, 1], friction in [0, 10], every pair once;
/// InputError naming the file, field and value.
PairTable load_pair_table(const std::string& path);

}  // namespace catchsim
