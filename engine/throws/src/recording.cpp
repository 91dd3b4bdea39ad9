#include "catchsim/throws/recording.hpp"

#include "catchsim/planners/estimation.hpp"
#include "csv.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

namespace catchsim {
namespace {

constexpr const char* kPosition[] = {"t", "x", "y", "z"};
/// The 99.9 % point of chi-square with 3 degrees of freedom: one sample's residual.
constexpr double kOneSampleChi2 = 16.27;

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

/// The free flight fitted under gravity alone to n points, as position and velocity at time t.
void flight_at(const TimedPoint* points, int n, const SegmentParams& params, double t, Eigen::Vector3d& p,
               Eigen::Vector3d& v) {
  Eigen::Vector3d p0, v0;
  (void)free_flight_chi2(points, n, params.gravity, params.noise_sigma, &p0, &v0);
  const double tau = t - points[0].first;
  const Eigen::Vector3d g(0.0, 0.0, -params.gravity);
  p = p0 + v0 * tau + 0.5 * g * tau * tau;
  v = v0 + g * tau;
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

Segmentation segment_throws(const Recording& recording, const SegmentParams& params) {
  if (!(params.window > 0.0) || !(params.noise_sigma > 0.0) || !(params.min_speed >= 0.0))
    throw InputError("segment: window, noise and speed must be positive, got " + format_value(params.window) + ", " +
                     format_value(params.noise_sigma) + ", " + format_value(params.min_speed));
  Segmentation out;
  const std::vector<RecordedSample>& s = recording.samples;
  std::vector<TimedPoint> points(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) points[i] = {s[i].t, s[i].p_W};
  std::int64_t next_id = 0;

  // The last sample of the free-flight window starting at sample k, or 0 when it is not one.
  auto free_window = [&](std::size_t k) -> std::size_t {
    std::size_t j = k;
    while (j < s.size() && s[j].t - s[k].t < params.window) {
      if (s[j].throw_id != s[k].throw_id || s[j].p_W.z() <= params.floor_z) return 0;
      if (j > k && s[j].t - s[j - 1].t > params.max_gap) return 0;
      ++j;
    }
    if (j >= s.size() || s[j].throw_id != s[k].throw_id || s[j].p_W.z() <= params.floor_z ||
        s[j].t - s[j - 1].t > params.max_gap || j - k + 1 < 4)
      return 0;
    const int count = static_cast<int>(j - k + 1);
    Eigen::Vector3d p0, v0;
    const double chi2 = free_flight_chi2(&points[k], count, params.gravity, params.noise_sigma, &p0, &v0);
    return free_flight_accepts(chi2, count) && v0.norm() >= params.min_speed ? j : 0;
  };

  std::size_t k = 0;
  while (k < s.size()) {
    std::size_t last = free_window(k);
    if (last == 0) {
      ++k;
      continue;
    }
    std::size_t first = k;
    for (std::size_t next = k + 1; next <= last; ++next) {
      const std::size_t end = free_window(next);
      if (end == 0) break;
      last = std::max(last, end);
    }
    // The run's first window may take in a sample or two of the hand, which the whole flight's
    // fit refuses (beyond the 99.9 % point of one sample's chi-square): start after them.
    auto trim = [&](std::size_t from, std::size_t to) {
      while (to - from + 1 > 4) {
        // Against the first window's fit (drag bends a whole flight away from gravity's parabola).
        // The fit's state is at its first sample, so that sample's residual is its distance from p0.
        std::size_t end = from;
        while (end < to && s[end + 1].t - s[from].t <= params.window) ++end;
        Eigen::Vector3d p0;
        (void)free_flight_chi2(&points[from], static_cast<int>(std::max<std::size_t>(end - from + 1, 4)),
                               params.gravity, params.noise_sigma, &p0);
        const double r2 = (s[from].p_W - p0).squaredNorm() / (params.noise_sigma * params.noise_sigma);
        if (r2 <= kOneSampleChi2) break;
        ++from;
      }
      return from;
    };
    first = trim(first, last);
    // A window refused by chance inside a flight (each is, 1 in 1000) must not cut it in two: a
    // run that resumes within a window's time joins this one when the two are one flight.
    while (true) {
      std::size_t resume = last + 1;
      while (resume < s.size() && s[resume].t - s[last].t <= params.window && free_window(resume) == 0) ++resume;
      if (resume >= s.size() || s[resume].t - s[last].t > params.window || s[resume].throw_id != s[first].throw_id)
        break;
      std::size_t joined = free_window(resume);
      for (std::size_t next = resume + 1; next <= joined; ++next) {
        const std::size_t end = free_window(next);
        if (end == 0) break;
        joined = std::max(joined, end);
      }
      // The flights fitted to the window before the joint and the one after must meet: in
      // position and velocity at the joint's middle, within what noise and drag over the gap allow.
      std::size_t from = last, to = resume;
      while (from > first && s[last].t - s[from - 1].t <= params.window) --from;
      while (to < joined && s[to + 1].t - s[resume].t <= params.window) ++to;
      const double t_mid = 0.5 * (s[last].t + s[resume].t), reach = s[resume].t - s[from].t;
      Eigen::Vector3d pa, va, pb, vb;
      flight_at(&points[from], static_cast<int>(last - from + 1), params, t_mid, pa, va);
      flight_at(&points[resume], static_cast<int>(to - resume + 1), params, t_mid, pb, vb);
      if ((pa - pb).norm() > 5.0 * params.noise_sigma + 0.5 * params.max_drag * reach * reach ||
          (va - vb).norm() > 0.05 + params.max_drag * reach)
        break;
      last = joined;
    }
    const double t0 = s[first].t, t1 = s[last].t;
    const std::int64_t id = recording.has_throw_ids ? s[first].throw_id : next_id;
    if (t1 - t0 < params.min_duration) {
      out.skipped.push_back({t0, t1, id,
                             "free flight of " + format_value(t1 - t0) + " s, shorter than " +
                                 format_value(params.min_duration) + " s"});
    } else {
      RecordedThrow rt;
      rt.id = id;
      rt.first = first;
      rt.last = last;
      rt.t0 = t0;
      rt.t1 = t1;
      // The release from the longest stretch from the first sample that gravity alone explains:
      // the whole flight without drag; with a tennis ball's, a fraction of a second.
      int count = static_cast<int>(last - first + 1);
      double chi2 =
          free_flight_chi2(&points[first], count, params.gravity, params.noise_sigma, &rt.release.p, &rt.release.v);
      while (!free_flight_accepts(chi2, count) && count > 8) {
        count /= 2;
        chi2 = free_flight_chi2(&points[first], count, params.gravity, params.noise_sigma, &rt.release.p, &rt.release.v);
      }
      rt.rms_residual = params.noise_sigma * std::sqrt(chi2 / (3.0 * count));
      out.throws.push_back(rt);
      ++next_id;
    }
    k = last + 1;
  }
  if (recording.has_throw_ids) {
    // A throw_id with no free flight in it is reported, not silently dropped.
    std::size_t i = 0;
    while (i < s.size()) {
      std::size_t j = i;
      while (j + 1 < s.size() && s[j + 1].throw_id == s[i].throw_id) ++j;
      bool found = false;
      for (const RecordedThrow& t : out.throws) found = found || t.id == s[i].throw_id;
      for (const SkippedStretch& t : out.skipped) found = found || t.id == s[i].throw_id;
      if (!found)
        out.skipped.push_back({s[i].t, s[j].t, s[i].throw_id,
                               s[j].t - s[i].t < params.window
                                   ? "shorter than one free-flight window (" + format_value(params.window) + " s)"
                                   : "no free flight (no " + format_value(params.window) +
                                         " s of samples fit a flight under gravity)"});
      i = j + 1;
    }
  }
  return out;
}

}  // namespace catchsim
