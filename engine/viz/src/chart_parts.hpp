#pragma once
// What the report's charts share: an unfilled series' fill and the extent of a set of values.

#include "catchsim/viz/figure.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace catchsim {

inline constexpr Color kNoFill{0, 0, 0, 0.0};

/// The smallest interval holding every finite value added.
struct Extent {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
};

}  // namespace catchsim
