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

/// The cutting of one recording, pass by pass; each member is a step of segment_throws.
class Segmenter {
 public:
  Segmenter(const Recording& recording, const SegmentParams& params)
      : r_(recording), s_(recording.samples), p_(params), points_(s_.size()) {
    for (std::size_t i = 0; i < s_.size(); ++i) points_[i] = {s_[i].t, s_[i].p_W};
  }

  Segmentation run() {
    Segmentation out;
    std::int64_t next_id = 0;
    std::size_t k = 0;
    while (k < s_.size()) {
      std::size_t last = free_window(k);
      if (last == 0) {
        ++k;
        continue;
      }
      last = run_end(k, last);
      const std::size_t first = trim(k, last);
      last = joined_end(first, last);
      const double t0 = s_[first].t, t1 = s_[last].t;
      const std::int64_t id = r_.has_throw_ids ? s_[first].throw_id : next_id;
      if (t1 - t0 < p_.min_duration) {
        out.skipped.push_back({t0, t1, id,
                               "free flight of " + format_value(t1 - t0) + " s, shorter than " +
                                   format_value(p_.min_duration) + " s"});
      } else {
        out.throws.push_back(release(id, first, last));
        ++next_id;
      }
      k = last + 1;
    }
    if (r_.has_throw_ids) report_ids_without_flight(out);
    return out;
  }

 private:
  /// The last sample of the free-flight window starting at sample k, or 0 when it is not one.
  std::size_t free_window(std::size_t k) const {
    std::size_t j = k;
    while (j < s_.size() && s_[j].t - s_[k].t < p_.window) {
      if (s_[j].throw_id != s_[k].throw_id || s_[j].p_W.z() <= p_.floor_z) return 0;
      if (j > k && s_[j].t - s_[j - 1].t > p_.max_gap) return 0;
      ++j;
    }
    if (j >= s_.size() || s_[j].throw_id != s_[k].throw_id || s_[j].p_W.z() <= p_.floor_z ||
        s_[j].t - s_[j - 1].t > p_.max_gap || j - k + 1 < 4)
      return 0;
    const int count = static_cast<int>(j - k + 1);
    Eigen::Vector3d p0, v0;
    const double chi2 = free_flight_chi2(&points_[k], count, p_.gravity, p_.noise_sigma, &p0, &v0);
    return free_flight_accepts(chi2, count) && v0.norm() >= p_.min_speed ? j : 0;
  }

  /// The end of the run of free windows that starts at k and whose first window ends at last.
  std::size_t run_end(std::size_t k, std::size_t last) const {
    for (std::size_t next = k + 1; next <= last; ++next) {
      const std::size_t end = free_window(next);
      if (end == 0) break;
      last = std::max(last, end);
    }
    return last;
  }

  /// The run's first window may take in a sample or two of the hand, which the whole flight's
  /// fit refuses (beyond the 99.9 % point of one sample's chi-square): the first sample after them.
  std::size_t trim(std::size_t from, std::size_t to) const {
    while (to - from + 1 > 4) {
      // Against the first window's fit (drag bends a whole flight away from gravity's parabola).
      // The fit's state is at its first sample, so that sample's residual is its distance from p0.
      std::size_t end = from;
      while (end < to && s_[end + 1].t - s_[from].t <= p_.window) ++end;
      Eigen::Vector3d p0;
      (void)free_flight_chi2(&points_[from], static_cast<int>(std::max<std::size_t>(end - from + 1, 4)), p_.gravity,
                             p_.noise_sigma, &p0);
      const double r2 = (s_[from].p_W - p0).squaredNorm() / (p_.noise_sigma * p_.noise_sigma);
      if (r2 <= kOneSampleChi2) break;
      ++from;
    }
    return from;
  }

  /// A window refused by chance inside a flight (each is, 1 in 1000) must not cut it in two: a run
  /// that resumes within a window's time joins this one when the two are one flight. The end of
  /// the flight from first, its runs joined.
  std::size_t joined_end(std::size_t first, std::size_t last) const {
    while (true) {
      std::size_t resume = last + 1;
      while (resume < s_.size() && s_[resume].t - s_[last].t <= p_.window && free_window(resume) == 0) ++resume;
      if (resume >= s_.size() || s_[resume].t - s_[last].t > p_.window || s_[resume].throw_id != s_[first].throw_id)
        return last;
      const std::size_t joined = run_end(resume, free_window(resume));
      // The flights fitted to the window before the joint and the one after must meet: in
      // position and velocity at the joint's middle, within what noise and drag over the gap allow.
      std::size_t from = last, to = resume;
      while (from > first && s_[last].t - s_[from - 1].t <= p_.window) --from;
      while (to < joined && s_[to + 1].t - s_[resume].t <= p_.window) ++to;
      const double t_mid = 0.5 * (s_[last].t + s_[resume].t), reach = s_[resume].t - s_[from].t;
      Eigen::Vector3d pa, va, pb, vb;
      flight_at(&points_[from], static_cast<int>(last - from + 1), p_, t_mid, pa, va);
      flight_at(&points_[resume], static_cast<int>(to - resume + 1), p_, t_mid, pb, vb);
      if ((pa - pb).norm() > 5.0 * p_.noise_sigma + 0.5 * p_.max_drag * reach * reach ||
          (va - vb).norm() > 0.05 + p_.max_drag * reach)
        return last;
      last = joined;
    }
  }

  /// The throw of samples [first, last]: the release from the longest stretch from the first
  /// sample that gravity alone explains (the whole flight without drag; with a tennis ball's, a
  /// fraction of a second).
  RecordedThrow release(std::int64_t id, std::size_t first, std::size_t last) const {
    RecordedThrow rt;
    rt.id = id;
    rt.first = first;
    rt.last = last;
    rt.t0 = s_[first].t;
    rt.t1 = s_[last].t;
    int count = static_cast<int>(last - first + 1);
    double chi2 = free_flight_chi2(&points_[first], count, p_.gravity, p_.noise_sigma, &rt.release.p, &rt.release.v);
    while (!free_flight_accepts(chi2, count) && count > 8) {
      count /= 2;
      chi2 = free_flight_chi2(&points_[first], count, p_.gravity, p_.noise_sigma, &rt.release.p, &rt.release.v);
    }
    rt.rms_residual = p_.noise_sigma * std::sqrt(chi2 / (3.0 * count));
    return rt;
  }

  /// A throw_id with no free flight in it is reported, not silently dropped.
  void report_ids_without_flight(Segmentation& out) const {
    std::size_t i = 0;
    while (i < s_.size()) {
      std::size_t j = i;
      while (j + 1 < s_.size() && s_[j + 1].throw_id == s_[i].throw_id) ++j;
      bool found = false;
      for (const RecordedThrow& t : out.throws) found = found || t.id == s_[i].throw_id;
      for (const SkippedStretch& t : out.skipped) found = found || t.id == s_[i].throw_id;
      if (!found)
        out.skipped.push_back({s_[i].t, s_[j].t, s_[i].throw_id,
                               s_[j].t - s_[i].t < p_.window
                                   ? "shorter than one free-flight window (" + format_value(p_.window) + " s)"
                                   : "no free flight (no " + format_value(p_.window) +
                                         " s of samples fit a flight under gravity)"});
      i = j + 1;
    }
  }

  const Recording& r_;
  const std::vector<RecordedSample>& s_;
  const SegmentParams& p_;
  std::vector<TimedPoint> points_;
};

}  // namespace

Segmentation segment_throws(const Recording& recording, const SegmentParams& params) {
  if (!(params.window > 0.0) || !(params.noise_sigma > 0.0) || !(params.min_speed >= 0.0))
    throw InputError("segment: window, noise and speed must be positive, got " + format_value(params.window) + ", " +
                     format_value(params.noise_sigma) + ", " + format_value(params.min_speed));
  return Segmenter(recording, params).run();
}

}  // namespace catchsim
