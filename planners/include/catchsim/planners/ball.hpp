#pragma once
/// Ball trajectory prediction (Eqn 2): b(t) = a0 t^2 + a1 t + a2 per axis, t measured from the
/// planning instant.

#include <Eigen/Core>

#include <string>

namespace catchsim {

inline constexpr double kGravity = 9.81;

/// The envelope of the ball states catchsim takes as input (a throw, a throws file, a problem given
/// from Python): each coordinate within 100 m of the world's origin and each velocity component
/// within 100 m/s. A throw a mobile manipulator could catch lies far inside it (a thrown tennis
/// ball flies at 5-30 m/s); a value beyond it is a unit or a parsing error, not a throw.
inline constexpr double kBallPositionLimit = 100.0;  ///< m, per axis
inline constexpr double kBallVelocityLimit = 100.0;  ///< m/s, per axis

/// InputError "where: p[1] must be in [-100, 100] m, got 1e+308" for a state outside the envelope
/// (or not finite).
void check_ball_envelope(const Eigen::Vector3d& p, const Eigen::Vector3d& v, const std::string& where);

struct BallParabola {
  Eigen::Vector3d a0 = Eigen::Vector3d(0.0, 0.0, -0.5 * kGravity);
  Eigen::Vector3d a1 = Eigen::Vector3d::Zero();
  Eigen::Vector3d a2 = Eigen::Vector3d::Zero();

  /// Drag-free flight from position p and velocity v (Eqn 1).
  static BallParabola ballistic(const Eigen::Vector3d& p, const Eigen::Vector3d& v,
                                double g = kGravity);

  /// The same flight seen from dt later: shifted(dt).position(t) == position(t + dt).
  BallParabola shifted(double dt) const;

  Eigen::Vector3d position(double t) const { return (a0 * t + a1) * t + a2; }
  Eigen::Vector3d velocity(double t) const { return 2.0 * a0 * t + a1; }
  Eigen::Vector3d acceleration() const { return 2.0 * a0; }

  /// Earliest t > 0 with b_z(t) = z (Eqn 10 for z = 0); +infinity when the ball never gets there.
  double time_to_height(double z) const;

  bool all_finite() const { return a0.allFinite() && a1.allFinite() && a2.allFinite(); }
};

}  // namespace catchsim
