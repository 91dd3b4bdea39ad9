#include "catchsim/throws/throws_csv.hpp"

#include "catchsim/core/csv.hpp"

#include "catchsim/planners/ball.hpp"

#include <algorithm>
#include <cmath>

namespace catchsim {
namespace {

constexpr const char* kRequired[] = {"px", "py", "pz", "vx", "vy", "vz"};
constexpr const char* kOptional[] = {"index", "aim_x", "aim_y", "aim_z", "flight_time"};

/// The column of each required field, or an explanation of what is wrong with the header.
std::string parse_header(const std::vector<std::string>& names, int (&column)[6]) {
  std::fill(std::begin(column), std::end(column), -1);
  for (std::size_t c = 0; c < names.size(); ++c) {
    bool known = false;
    for (int k = 0; k < 6; ++k)
      if (names[c] == kRequired[k]) {
        if (column[k] >= 0) return "column " + names[c] + " twice";
        column[k] = static_cast<int>(c);
        known = true;
      }
    for (const char* o : kOptional) known = known || names[c] == o;
    if (!known) return "unknown column '" + fields::shown_word(names[c]) + "'";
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

std::vector<Throw> read_throws_csv(const std::string& path) {
  csv::Rows rows(path, "throws file");
  std::vector<Throw> out;
  std::vector<std::string> row;
  int column[6];
  std::size_t width = 0;
  while (rows.next(row)) {
    if (width == 0) {
      const std::string problem = parse_header(row, column);
      if (!problem.empty()) {
        rows.bad("expected the header naming px,py,pz,vx,vy,vz (index, aim_x, aim_y, aim_z, flight_time may come "
                 "along): " + problem + " in '" + fields::shown_word(rows.text()) + "'");
        break;
      }
      width = row.size();
      continue;
    }
    if (row.size() != width) {
      rows.bad("expected " + std::to_string(width) + " values, got " + std::to_string(row.size()));
      continue;
    }
    double v[6];
    bool ok = true;
    for (int k = 0; k < 6 && ok; ++k) {
      const std::string& c = row[static_cast<std::size_t>(column[k])];
      ok = csv::finite_number(c, v[k]);
      if (!ok) rows.bad(std::string("column ") + kRequired[k] + ": '" + fields::shown_word(c) + "' is not a finite number");
    }
    if (!ok) continue;
    const Throw t{Eigen::Vector3d(v[0], v[1], v[2]), Eigen::Vector3d(v[3], v[4], v[5])};
    try {
      check_ball_envelope(t.p, t.v, "throw");
      out.push_back(t);
    } catch (const InputError& e) {
      rows.bad(e.what());
    }
  }
  if (width == 0 && rows.bad_lines() == 0) throw InputError(path + ": no header line naming px,py,pz,vx,vy,vz");
  rows.throw_if_bad();
  if (out.empty()) throw InputError(path + ": no throws after the header");
  return out;
}

}  // namespace catchsim
