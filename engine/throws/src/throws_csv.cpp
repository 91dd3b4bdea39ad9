#include "catchsim/throws/throws_csv.hpp"

#include "catchsim/core/csv.hpp"

#include "catchsim/planners/ball.hpp"

#include <algorithm>
#include <cmath>

namespace catchsim {
namespace {

constexpr const char* kRequired[] = {"px", "py", "pz", "vx", "vy", "vz"};
/// The optional columns; the aim's four are read when all four are there.
constexpr const char* kOptional[] = {"aim_x", "aim_y", "aim_z", "flight_time", "index"};
constexpr int kAimColumns = 4;

/// The column of each required field (0..5) and optional one (6..), -1 where absent, or an
/// explanation of what is wrong with the header.
std::string parse_header(const std::vector<std::string>& names, int (&column)[11]) {
  std::fill(std::begin(column), std::end(column), -1);
  for (std::size_t c = 0; c < names.size(); ++c) {
    int k = 0;
    while (k < 11 && names[c] != (k < 6 ? kRequired[k] : kOptional[k - 6])) ++k;
    if (k == 11) return "unknown column '" + fields::shown_word(names[c]) + "'";
    if (column[k] >= 0) return "column " + names[c] + " twice";
    column[k] = static_cast<int>(c);
  }
  for (int k = 0; k < 6; ++k)
    if (column[k] < 0) return std::string("no column ") + kRequired[k];
  return "";
}

}  // namespace

void write_throws_csv(const std::string& path, const ThrowDistribution& d, std::uint64_t seed, int count) {
  // Streamed: 100 million throws are 20 GB of text, never held (whole or not at all all the same).
  fields::FileWriter file(path);
  std::ostream& csv = file.stream();
  csv << "index,px,py,pz,vx,vy,vz,aim_x,aim_y,aim_z,flight_time\n";
  csv.precision(17);
  for (int i = 0; i < count; ++i) {
    const ResolvedThrow t = resolve_throw(d, seed, static_cast<std::uint64_t>(i));
    csv << i << "," << t.release.p.x() << "," << t.release.p.y() << "," << t.release.p.z() << "," << t.release.v.x()
        << "," << t.release.v.y() << "," << t.release.v.z() << "," << t.aim.x() << "," << t.aim.y() << "," << t.aim.z()
        << "," << t.flight_time << "\n";
  }
  file.commit();
}

void closest_approach(ResolvedThrow& t, const Eigen::Vector3d& target, double horizon) {
  // The distance squared is a quartic in t: scanned at 1 ms, then narrowed by golden sections.
  const BallParabola b = BallParabola::ballistic(t.release.p, t.release.v);
  auto distance2 = [&](double s) { return (b.position(s) - target).squaredNorm(); };
  constexpr double kScan = 1e-3;
  double best = 0.0;
  for (double s = kScan; s <= horizon; s += kScan)
    if (distance2(s) < distance2(best)) best = s;
  double lo = std::max(0.0, best - kScan), hi = std::min(horizon, best + kScan);
  const double r = (std::sqrt(5.0) - 1.0) / 2.0;
  for (int k = 0; k < 60; ++k) {
    const double a = hi - r * (hi - lo), c = lo + r * (hi - lo);
    if (distance2(a) < distance2(c)) hi = c;
    else lo = a;
  }
  t.flight_time = 0.5 * (lo + hi);
  t.aim = b.position(t.flight_time);
}

std::vector<ResolvedThrow> read_throws_csv(const std::string& path, const Eigen::Vector3d& target) {
  csv::Rows rows(path, "throws file");
  std::vector<ResolvedThrow> out;
  std::vector<std::string> row;
  int column[11];
  std::size_t width = 0;
  bool aimed = false;
  while (rows.next(row)) {
    if (width == 0) {
      const std::string problem = parse_header(row, column);
      if (!problem.empty()) {
        rows.bad("expected the header naming px,py,pz,vx,vy,vz (index, aim_x, aim_y, aim_z, flight_time may come "
                 "along): " + problem + " in '" + fields::shown_word(rows.text()) + "'");
        break;
      }
      aimed = std::all_of(column + 6, column + 6 + kAimColumns, [](int c) { return c >= 0; });
      width = row.size();
      continue;
    }
    if (row.size() != width) {
      rows.bad("expected " + std::to_string(width) + " values, got " + std::to_string(row.size()));
      continue;
    }
    const int read = aimed ? 6 + kAimColumns : 6;
    double v[10];
    bool ok = true;
    for (int k = 0; k < read && ok; ++k) {
      const std::string& c = row[static_cast<std::size_t>(column[k])];
      ok = csv::finite_number(c, v[k]);
      if (!ok)
        rows.bad(std::string("column ") + (k < 6 ? kRequired[k] : kOptional[k - 6]) + ": '" + fields::shown_word(c) +
                 "' is not a finite number");
    }
    if (ok && aimed && !(v[9] > 0.0)) {
      rows.bad("column flight_time: " + fields::shown_word(row[static_cast<std::size_t>(column[9])]) +
               " is not a time > 0 s");
      ok = false;
    }
    if (!ok) continue;
    ResolvedThrow t;
    t.release = Throw{Eigen::Vector3d(v[0], v[1], v[2]), Eigen::Vector3d(v[3], v[4], v[5])};
    try {
      check_ball_envelope(t.release.p, t.release.v, "throw");
    } catch (const InputError& e) {
      rows.bad(e.what());
      continue;
    }
    if (aimed) {
      t.aim = Eigen::Vector3d(v[6], v[7], v[8]);
      t.flight_time = v[9];
    } else {
      closest_approach(t, target);
    }
    out.push_back(t);
  }
  if (width == 0 && rows.bad_lines() == 0) throw InputError(path + ": no header line naming px,py,pz,vx,vy,vz");
  rows.throw_if_bad();
  if (out.empty()) throw InputError(path + ": no throws after the header");
  return out;
}

}  // namespace catchsim
