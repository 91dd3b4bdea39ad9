#include "catchsim/throws/segmentation.hpp"

#include "catchsim/planners/estimation.hpp"
#include "catchsim/core/csv.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

namespace catchsim {
namespace {

/// The 99.9 % point of chi-square with 3 degrees of freedom: one sample's residual.
constexpr double kOneSampleChi2 = 16.27;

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
