#include "catchsim/recordings/recording.hpp"

#include "catchsim/core/csv.hpp"
#include "catchsim/robot/types.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

namespace catchsim {
namespace {

constexpr const char* kPosition[] = {"t", "x", "y", "z"};

struct Columns {
  int at[4] = {-1, -1, -1, -1};  ///< t, x, y, z
  int frame = -1, throw_id = -1;
  std::size_t width = 0;
};

/// The columns of the header, or what is wrong with it.
std::string parse_header(const std::vector<std::string>& names, Columns& c) {
  for (std::size_t i = 0; i < names.size(); ++i) {
    const int col = static_cast<int>(i);
    int* slot = nullptr;
    for (int k = 0; k < 4; ++k)
      if (names[i] == kPosition[k]) slot = &c.at[k];
    if (names[i] == "frame") slot = &c.frame;
    if (names[i] == "throw_id") slot = &c.throw_id;
    if (slot == nullptr) return "unknown column '" + fields::shown_word(names[i]) + "'";
    if (*slot >= 0) return "column " + names[i] + " twice";
    *slot = col;
  }
  for (int k = 0; k < 4; ++k)
    if (c.at[k] < 0) return std::string("no column ") + kPosition[k];
  c.width = names.size();
  return "";
}

}  // namespace

Eigen::Vector3d RecordingFrame::to_world(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d axes = y_up ? Eigen::Vector3d(p.x(), -p.z(), p.y()) : p;
  const double yaw = yaw_deg * kPi / 180.0, c = std::cos(yaw), s = std::sin(yaw);
  const Eigen::Vector3d q = unit * axes;
  return Eigen::Vector3d(c * q.x() - s * q.y(), s * q.x() + c * q.y(), q.z()) + offset;
}

RecordingFrame with_placement(RecordingFrame frame, const std::string& text, const std::string& flag) {
  std::error_code ec;
  if (std::filesystem::is_regular_file(text, ec)) {
    // A calibration file: its first line that is not blank or a # comment holds x,y,z,yaw_deg.
    std::istringstream in(fields::read_file(text, "recording transform", 1u << 16));
    for (std::string line; std::getline(in, line);) {
      line = csv::trim(line);
      if (line.empty() || line[0] == '#') continue;
      return with_placement(frame, line, flag + " " + text);
    }
    throw InputError(flag + " " + text + ": the file holds no x,y,z,yaw_deg line");
  }
  const std::vector<std::string> parts = csv::cells(text);
  double v[4];
  bool ok = parts.size() == 4;
  for (std::size_t i = 0; ok && i < 4; ++i) ok = csv::finite_number(parts[i], v[i]);
  if (!ok) throw InputError(flag + ": expected x,y,z,yaw_deg (m, m, m, degrees), got '" + fields::shown_word(text) + "'");
  frame.offset = Eigen::Vector3d(v[0], v[1], v[2]);
  frame.yaw_deg = v[3];
  return frame;
}

void write_recording_csv(const std::string& path, const std::vector<RecordedSample>& samples, bool throw_ids) {
  std::string text = throw_ids ? "t,x,y,z,throw_id\n" : "t,x,y,z\n";
  char line[160];
  for (const RecordedSample& s : samples) {
    const int n = std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g", s.t, s.p_W.x(), s.p_W.y(), s.p_W.z());
    text.append(line, static_cast<std::size_t>(n));
    if (throw_ids) text += "," + std::to_string(s.throw_id);
    text += "\n";
  }
  fields::write_file(path, text);
}

Recording read_recording_csv(const std::string& path, const RecordingFrame& frame) {
  csv::Rows rows(path, "recording");
  if (!(frame.unit > 0.0) || !std::isfinite(frame.unit))
    throw InputError(path + ": the length unit must be finite and > 0, got " + format_value(frame.unit));
  Recording r;
  r.source = path;
  Columns c;
  std::vector<std::string> row;
  auto report = [&](const std::string& what) { rows.bad(what); };
  while (rows.next(row)) {
    if (c.width == 0) {
      const std::string problem = parse_header(row, c);
      if (!problem.empty()) {
        report("expected the header naming t,x,y,z (frame and throw_id may come along): " + problem + " in '" +
               fields::shown_word(rows.text()) + "'");
        break;
      }
      r.has_throw_ids = c.throw_id >= 0;
      continue;
    }
    if (row.size() != c.width) {
      report("expected " + std::to_string(c.width) + " values, got " + std::to_string(row.size()));
      continue;
    }
    double v[4];
    bool ok = true;
    for (int k = 0; k < 4 && ok; ++k) {
      const std::string& cell = row[static_cast<std::size_t>(c.at[k])];
      ok = csv::finite_number(cell, v[k]);
      if (!ok) report(std::string("column ") + kPosition[k] + ": '" + fields::shown_word(cell) + "' is not a finite number");
    }
    if (!ok) continue;
    RecordedSample s;
    s.t = v[0];
    s.p_W = frame.to_world(Eigen::Vector3d(v[1], v[2], v[3]));
    s.line = rows.line();
    if (c.throw_id >= 0) {
      const std::string& cell = row[static_cast<std::size_t>(c.throw_id)];
      double id = 0.0;
      if (!csv::finite_number(cell, id) || id != std::floor(id) || std::abs(id) > 1e15) {
        report("column throw_id: '" + fields::shown_word(cell) + "' is not an integer");
        continue;
      }
      s.throw_id = static_cast<std::int64_t>(id);
    }
    if (c.frame >= 0 && !frame.frame.empty() && row[static_cast<std::size_t>(c.frame)] != frame.frame) {
      report("column frame: '" + fields::shown_word(row[static_cast<std::size_t>(c.frame)]) + "', expected '" + fields::shown_word(frame.frame) + "'");
      continue;
    }
    if (!r.samples.empty()) {
      const RecordedSample& prev = r.samples.back();
      const bool same_throw = !r.has_throw_ids || prev.throw_id == s.throw_id;
      if (same_throw && !(s.t > prev.t)) {
        report("t = " + format_value(s.t) + " s does not follow " + format_value(prev.t) + " s (line " +
               std::to_string(prev.line) + "): stamps must increase");
        continue;
      }
      if (r.has_throw_ids && same_throw && s.t - prev.t > frame.max_gap) {
        report("a gap of " + format_value(s.t - prev.t) + " s inside throw " + std::to_string(s.throw_id) +
               " (more than " + format_value(frame.max_gap) + " s)");
        continue;
      }
    }
    r.samples.push_back(s);
  }
  if (c.width == 0 && rows.bad_lines() == 0) throw InputError(path + ": no header line naming t,x,y,z");
  rows.throw_if_bad();
  if (r.samples.empty()) throw InputError(path + ": no samples after the header");
  return r;
}

}  // namespace catchsim
