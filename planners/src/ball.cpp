#include "catchsim/planners/ball.hpp"

#include "catchsim/robot/types.hpp"

#include <cmath>
#include <limits>

namespace catchsim {

void check_ball_envelope(const Eigen::Vector3d& p, const Eigen::Vector3d& v, const std::string& where) {
  auto check = [&](const Eigen::Vector3d& x, const char* name, double limit, const char* unit) {
    for (int i = 0; i < 3; ++i)
      if (!(std::abs(x[i]) <= limit))
        throw InputError(where + ": " + name + "[" + std::to_string(i) + "] must be in [-" + format_value(limit) +
                         ", " + format_value(limit) + "] " + unit + ", got " + format_value(x[i]));
  };
  check(p, "p", kBallPositionLimit, "m");
  check(v, "v", kBallVelocityLimit, "m/s");
}

BallParabola BallParabola::ballistic(const Eigen::Vector3d& p, const Eigen::Vector3d& v, double g) {
  BallParabola b;
  b.a0 = Eigen::Vector3d(0.0, 0.0, -0.5 * g);
  b.a1 = v;
  b.a2 = p;
  return b;
}

BallParabola BallParabola::shifted(double dt) const {
  BallParabola b;
  b.a0 = a0;
  b.a1 = 2.0 * a0 * dt + a1;
  b.a2 = (a0 * dt + a1) * dt + a2;
  return b;
}

double BallParabola::time_to_height(double z) const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double a = a0.z(), b = a1.z(), c = a2.z() - z;
  if (a == 0.0) {
    if (b == 0.0) return kInf;
    const double t = -c / b;
    return t > 0.0 ? t : kInf;
  }
  const double disc = b * b - 4.0 * a * c;
  if (disc < 0.0) return kInf;
  const double s = std::sqrt(disc);
  // Numerically stable roots; keep the smallest positive one.
  const double q = -0.5 * (b + std::copysign(s, b));
  double best = kInf;
  for (double t : {q / a, q != 0.0 ? c / q : kInf})
    if (t > 0.0 && t < best) best = t;
  return best;
}

}  // namespace catchsim
