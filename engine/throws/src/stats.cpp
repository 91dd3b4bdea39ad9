#include "catchsim/throws/stats.hpp"

#include <algorithm>
#include <cmath>

namespace catchsim {

double percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double rank = std::ceil(p * static_cast<double>(values.size()));
  return values[static_cast<std::size_t>(std::clamp(rank, 1.0, static_cast<double>(values.size()))) - 1];
}

double mean(const std::vector<double>& values) {
  if (values.empty()) return 0.0;
  double sum = 0.0;
  for (double v : values) sum += v;
  return sum / static_cast<double>(values.size());
}

Proportion wilson_interval(int k, int n) {
  if (n <= 0) return {};
  const double nn = n, phat = k / nn, z = 1.959963984540054;
  const double denom = 1 + z * z / nn;
  const double centre = (phat + z * z / (2 * nn)) / denom;
  const double half = z * std::sqrt(phat * (1 - phat) / nn + z * z / (4 * nn * nn)) / denom;
  return {phat, std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

Proportion difference_interval(int a, int n, int b, int m) {
  const Proportion p = wilson_interval(a, n), q = wilson_interval(b, m);
  const double d = p.rate - q.rate;
  return {d, d - std::hypot(p.rate - p.low, q.high - q.rate), d + std::hypot(p.high - p.rate, q.rate - q.low)};
}

}  // namespace catchsim
