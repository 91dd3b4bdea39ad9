#pragma once
/// Where the controller believes the base is. With the motion capture tracking the base (the
/// paper's set-up) it sees the true pose; from wheel odometry it sees the true pose plus an error
/// that grows with the distance driven: a scale error of the wheels' effective radius and a
/// random walk for slip (mecanum rollers slip, the more the faster they change speed).

#include "catchsim/throws/random.hpp"
#include "catchsim/core/fields.hpp"
#include "catchsim/robot/types.hpp"

namespace catchsim {

struct OdometryParams {
  /// Relative error of the distance odometry reports along each axis (0.02: 2 % too far).
  double scale_error = 0.0;
  /// Slip: the error's random walk per axis, m per square root of the metre driven on that axis.
  double slip_sigma = 0.0;

  void fields(fields::Archive& a);
  void validate() const;
  bool ideal() const { return scale_error == 0.0 && slip_sigma == 0.0; }
};

/// The base's measured state over a trial, stepped once per control step; draws from
/// Rng(seed, trial_index, 6), two per step whatever the motion.
class Odometry {
 public:
  Odometry(const OdometryParams& params, std::uint64_t seed, std::uint64_t trial_index);
  /// The joint state as the controller sees it, given the true one; the base joints carry the
  /// error accumulated so far, then the error grows by this step's motion over dt.
  void measure(JointVector& q, JointVector& qd, double dt);
  /// The error on the base's x and y now, m.
  double error(int axis) const { return error_[axis]; }

 private:
  OdometryParams params_;
  Rng rng_;
  double error_[2] = {0.0, 0.0};
};

}  // namespace catchsim
