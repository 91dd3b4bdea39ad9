#include "catchsim/experiments/throws_csv.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace catchsim {
namespace {

constexpr const char* kRequired[] = {"px", "py", "pz", "vx", "vy", "vz"};
constexpr const char* kOptional[] = {"index", "aim_x", "aim_y", "aim_z", "flight_time"};

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  return b == std::string::npos ? "" : s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) out.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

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
    if (!known) return "unknown column '" + names[c] + "'";
  }
  for (int k = 0; k < 6; ++k)
    if (column[k] < 0) return std::string("no column ") + kRequired[k];
  return "";
}

}  // namespace

void write_throws_csv(const std::string& path, const ThrowDistribution& d, std::uint64_t seed, int count) {
  std::ofstream csv(path);
  if (!csv) throw InputError(path + ": cannot write");
  csv << "index,px,py,pz,vx,vy,vz,aim_x,aim_y,aim_z,flight_time\n";
  csv.precision(17);
  for (int i = 0; i < count; ++i) {
    const ResolvedThrow t = resolve_throw(d, seed, static_cast<std::uint64_t>(i));
    csv << i << "," << t.release.p.x() << "," << t.release.p.y() << "," << t.release.p.z() << "," << t.release.v.x()
        << "," << t.release.v.y() << "," << t.release.v.z() << "," << t.aim.x() << "," << t.aim.y() << "," << t.aim.z()
        << "," << t.flight_time << "\n";
  }
  if (!csv.flush()) throw InputError(path + ": write failed");
}

std::vector<Throw> read_throws_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open throws file");
  std::vector<Throw> out;
  std::string line, errors;
  int line_no = 0, bad = 0, column[6];
  std::size_t width = 0;
  auto report = [&](const std::string& what) {
    if (++bad <= 20) errors += "\n  " + path + ":" + std::to_string(line_no) + ": " + what;
  };
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const std::vector<std::string> row = cells(t);
    if (width == 0) {
      const std::string problem = parse_header(row, column);
      if (!problem.empty()) {
        report("expected the header naming px,py,pz,vx,vy,vz (index, aim_x, aim_y, aim_z, flight_time may come "
               "along): " + problem + " in '" + line + "'");
        break;
      }
      width = row.size();
      continue;
    }
    if (row.size() != width) {
      report("expected " + std::to_string(width) + " values, got " + std::to_string(row.size()));
      continue;
    }
    double v[6];
    bool ok = true;
    for (int k = 0; k < 6 && ok; ++k) {
      const std::string& c = row[static_cast<std::size_t>(column[k])];
      errno = 0;
      char* end = nullptr;
      v[k] = std::strtod(c.c_str(), &end);
      ok = !c.empty() && end == c.c_str() + c.size() && errno != ERANGE && std::isfinite(v[k]);
      if (!ok) report(std::string("column ") + kRequired[k] + ": '" + c + "' is not a finite number");
    }
    if (ok) out.push_back({Eigen::Vector3d(v[0], v[1], v[2]), Eigen::Vector3d(v[3], v[4], v[5])});
  }
  if (width == 0 && bad == 0) throw InputError(path + ": no header line naming px,py,pz,vx,vy,vz");
  if (bad > 0) throw InputError(path + ": " + std::to_string(bad) + " bad line" + (bad > 1 ? "s" : "") + errors);
  if (out.empty()) throw InputError(path + ": no throws after the header");
  return out;
}

}  // namespace catchsim
