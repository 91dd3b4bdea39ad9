#pragma once
/// The cup as the simulator builds it: its shape (catchsim/robot/cup.hpp) and how the ball meets
/// it (its surface's pair), attached to the robot's cup link in place of whatever the URDF says.

#include "catchsim/sim/robot_description.hpp"
#include "catchsim/sim/surfaces.hpp"
#include "catchsim/robot/cup.hpp"

#include <string>

namespace catchsim {

struct CupDescription {
  CupShape shape;
  SurfaceContact surface{"lining", 0.0, 1.0, 0.0, 0.0};

  /// The shape's fields and the surface (trial.cup). A recording from before the pair table has
  /// no surface: the trial configuration gives it the product rule's (TrialConfig::shared_fields).
  void fields(fields::Archive& a);
  void validate(double ball_radius) const;
  /// The largest speed relative to the cup at which a ball of this radius, struck into it along
  /// its axis, stays in (retention_speed): it rebounds from its seat, where the inside first widens
  /// to the ball's radius (or the flat bottom), with the surface's restitution at that speed, and
  /// must climb to the rim against gravity. Infinite for a cup without an inside (a URDF's).
  double retention_speed(double ball_radius) const;
};

/// A cup file (assets/cups/NAME.json): its shape and the material of its surface, whose pair
/// with the ball the pair table gives. InputError naming the file, field and value.
CupDescription load_cup(const std::string& path);

/// The description with the cup on `link`: its collision pieces, a visual mesh, its mass added to
/// the link's own, and its surface. A cup of kind urdf keeps the link's shapes. A link that has
/// collision shapes of its own must agree with the cup in reach (radius about the axis and
/// height, within 2 mm), and they are replaced; InputError naming both values otherwise.
RobotDescription with_cup(const RobotDescription& description, const CupDescription& cup, const std::string& link);

}  // namespace catchsim
