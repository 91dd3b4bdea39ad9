#include "catchsim/throws/recorded_flight.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace catchsim {
namespace {

/// The samples a fit may span: a recorded throw at 1 kHz for 10 s is 10,000; more is not a throw.
constexpr std::size_t kMaxSamples = 1000000;

/// Least-squares quadratic p(tau) = c0 + c1 tau + c2 tau^2 through (t[i] - t_ref, p[i]) for i in
/// [first, last]; tau is scaled by the span so that the normal equations stay well conditioned.
void fit_quadratic(const std::vector<double>& t, const std::vector<Eigen::Vector3d>& p, std::size_t first,
                   std::size_t last, double t_ref, Eigen::Vector3d& c0, Eigen::Vector3d& c1, Eigen::Vector3d& c2) {
  const double scale = std::max(1e-6, std::max(std::abs(t[first] - t_ref), std::abs(t[last] - t_ref)));
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d b = Eigen::Matrix3d::Zero();  // column per axis
  for (std::size_t i = first; i <= last; ++i) {
    const double s = (t[i] - t_ref) / scale;
    const Eigen::Vector3d phi(1.0, s, s * s);
    A += phi * phi.transpose();
    b += phi * p[i].transpose();
  }
  const Eigen::Matrix3d c = A.ldlt().solve(b);  // rows: coefficients in the scaled time
  c0 = c.row(0).transpose();
  c1 = c.row(1).transpose() / scale;
  c2 = c.row(2).transpose() / (scale * scale);
}

}  // namespace

void RecordedFlight::fields(fields::Archive& a) {
  a.text("recording", recording);
  a.text("hash", hash);
  a.integer("throw_id", throw_id, -(1LL << 62), 1LL << 62);
  a.number("t_origin", t_origin);
  std::size_t n = t.size();
  a.sequence("samples", n, 4, kMaxSamples, [&](std::size_t i, fields::Archive& e) {
    if (t.size() <= i) {
      t.resize(i + 1);
      p_W.resize(i + 1);
    }
    double row[4] = {t[i], p_W[i].x(), p_W[i].y(), p_W[i].z()};
    e.numbers("", row, 4);
    t[i] = row[0];
    p_W[i] = Eigen::Vector3d(row[1], row[2], row[3]);
  });
  t.resize(n);
  p_W.resize(n);
}

void RecordedFlight::validate(const std::string& where) const {
  if (t.size() != p_W.size()) throw InputError(where + ": samples: times and positions differ in number");
  if (t.size() < 4) throw InputError(where + ": samples: a flight needs 4 samples or more, got " + std::to_string(t.size()));
  if (!std::isfinite(t_origin)) throw InputError(where + ": t_origin: must be finite, got " + format_value(t_origin));
  if (t[0] != 0.0) throw InputError(where + ": samples[0]: t must be 0 (times count from the first), got " + format_value(t[0]));
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i]) || !p_W[i].allFinite())
      throw InputError(where + ": samples[" + std::to_string(i) + "]: must be finite");
    if (i > 0 && !(t[i] > t[i - 1]))
      throw InputError(where + ": samples[" + std::to_string(i) + "]: t = " + format_value(t[i]) +
                       " s does not follow " + format_value(t[i - 1]) + " s");
  }
}

RecordedFlight recorded_flight(const Recording& recording, const RecordedThrow& thrown, const std::string& hash) {
  RecordedFlight f;
  f.recording = recording.source;
  f.hash = hash;
  f.throw_id = thrown.id;
  f.t_origin = recording.samples.at(thrown.first).t;
  for (std::size_t i = thrown.first; i <= thrown.last && i < recording.samples.size(); ++i) {
    f.t.push_back(recording.samples[i].t - f.t_origin);
    f.p_W.push_back(recording.samples[i].p_W);
  }
  f.validate(recording.source + ": throw " + std::to_string(thrown.id));
  return f;
}

std::string recorded_flight_json(const RecordedFlight& flight) { return fields::to_json(flight); }

RecordedFlight recorded_flight_from_json(const std::string& text, const std::string& where) {
  RecordedFlight f;
  fields::from_json(text, where, f);
  f.validate(where);
  return f;
}

FlightPath::FlightPath(const RecordedFlight& flight, double gravity)
    : gravity_(gravity), t_(flight.t), samples_(flight.p_W) {
  flight.validate(flight.recording);
  const std::size_t n = t_.size();
  p_.resize(n);
  v_.resize(n);
  std::size_t first = 0, last = 0;
  for (std::size_t i = 0; i < n; ++i) {
    while (t_[i] - t_[first] > kHalfWindow) ++first;
    while (last + 1 < n && t_[last + 1] - t_[i] <= kHalfWindow) ++last;
    // At least five samples, taken from whichever side has them (the ends are one-sided).
    std::size_t lo = first, hi = last;
    while (hi - lo < 4 && (lo > 0 || hi + 1 < n)) {
      if (lo > 0) --lo;
      if (hi - lo < 4 && hi + 1 < n) ++hi;
    }
    Eigen::Vector3d c0, c1, c2;
    fit_quadratic(t_, samples_, lo, hi, t_[i], c0, c1, c2);
    p_[i] = c0;
    v_[i] = c1;
  }
}

void FlightPath::state(double t, Eigen::Vector3d& p, Eigen::Vector3d& v) const {
  if (!(t > 0.0)) {
    p = p_.front();
    v = v_.front();
    return;
  }
  const Eigen::Vector3d g(0.0, 0.0, -gravity_);
  if (t >= t_.back()) {
    const double dt = t - t_.back();
    p = p_.back() + v_.back() * dt + 0.5 * g * dt * dt;
    v = v_.back() + g * dt;
    return;
  }
  const std::size_t k = static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin()) - 1;
  const double h = t_[k + 1] - t_[k], s = (t - t_[k]) / h;
  const double s2 = s * s, s3 = s2 * s;
  // Cubic Hermite basis and its derivative in s.
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
  const double d00 = 6 * s2 - 6 * s, d10 = 3 * s2 - 4 * s + 1, d01 = -6 * s2 + 6 * s, d11 = 3 * s2 - 2 * s;
  p = h00 * p_[k] + h10 * h * v_[k] + h01 * p_[k + 1] + h11 * h * v_[k + 1];
  v = (d00 * p_[k] + d01 * p_[k + 1]) / h + d10 * v_[k] + d11 * v_[k + 1];
}

BallParabola FlightPath::future(double t) const {
  const std::size_t first = static_cast<std::size_t>(std::lower_bound(t_.begin(), t_.end(), t - 1e-12) - t_.begin());
  if (t_.size() - first < static_cast<std::size_t>(kMinFutureSamples)) {
    Eigen::Vector3d p, v;
    state(t, p, v);
    return BallParabola::ballistic(p, v, gravity_);
  }
  BallParabola b;
  fit_quadratic(t_, samples_, first, t_.size() - 1, t, b.a2, b.a1, b.a0);
  return b;
}

}  // namespace catchsim
