#pragma once
/// A throw cut from a recording, as a trial flies it: the recording's own samples (what the motion
/// capture saw), and a smooth path through them (where the physical ball is until it touches the
/// robot). Upstream of the simulation, like a Throw: recording -> flight -> trial -> record.

#include "catchsim/throws/segmentation.hpp"
#include "catchsim/planners/ball.hpp"
#include "catchsim/core/fields.hpp"

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace catchsim {

struct RecordedFlight {
  std::string recording;  ///< the file it was cut from, as given
  std::string hash;       ///< of that file's bytes ("fnv1a64:..."), which identifies it
  std::int64_t throw_id = 0;
  double t_origin = 0.0;  ///< s: the recording's stamp of the first sample, which the trial's t = 0 is
  /// The samples in the world frame, t counted from the first (t[0] = 0), increasing.
  std::vector<double> t;
  std::vector<Eigen::Vector3d> p_W;

  /// recording, hash, throw_id, t_origin and the samples as [t, x, y, z] rows (replay headers).
  void fields(fields::Archive& a);
  /// InputError naming `where`: fewer than 4 samples, a non-finite value, t[0] != 0, stamps not
  /// increasing.
  void validate(const std::string& where) const;
  double duration() const { return t.empty() ? 0.0 : t.back(); }
};

/// The flight of `thrown` from `recording` (its samples first..last), identified by `hash`.
RecordedFlight recorded_flight(const Recording& recording, const RecordedThrow& thrown, const std::string& hash);

std::string recorded_flight_json(const RecordedFlight& flight);
/// Every field required, then validated; InputError "where: ...".
RecordedFlight recorded_flight_from_json(const std::string& text, const std::string& where);

/// A smooth path through a flight's samples: at each sample, the position and velocity of a
/// quadratic fitted by least squares to the samples within kHalfWindow of it (so the path follows
/// what gravity alone does not explain, such as drag and spin, and averages the noise), joined by
/// cubic Hermite segments; ballistic past the last sample.
class FlightPath {
 public:
  /// s: each sample's fit spans this either side (21 samples at 100 Hz). A quadratic over 0.2 s
  /// misses a tennis ball's drag by under 0.5 mm at 6 m/s, and averages 2 mm noise to ~0.6 mm.
  static constexpr double kHalfWindow = 0.1;

  FlightPath(const RecordedFlight& flight, double gravity);

  double end_time() const { return t_.back(); }
  /// The ball's position and velocity at t (s from the first sample); at t < 0 the first sample's.
  void state(double t, Eigen::Vector3d& p, Eigen::Vector3d& v) const;
  /// The parabola (free acceleration) fitted to the samples at or after t, from t: the rest of the
  /// recorded flight as one parabola, for a planner that knows the whole flight. Ballistic from
  /// state(t) when fewer than kMinFutureSamples remain.
  BallParabola future(double t) const;
  static constexpr int kMinFutureSamples = 10;

 private:
  double gravity_;
  std::vector<double> t_;
  std::vector<Eigen::Vector3d> samples_, p_, v_;
};

}  // namespace catchsim
