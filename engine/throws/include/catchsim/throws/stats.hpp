#pragma once
/// Summary statistics shared by the benchmarks, campaigns and reports.

#include <vector>

namespace catchsim {

/// The nearest-rank p-quantile (p in [0, 1]) of the values; 0 for none.
double percentile(std::vector<double> values, double p);
/// The mean of the values; 0 for none.
double mean(const std::vector<double>& values);

/// A proportion k of n with its Wilson score 95 % interval.
struct Proportion {
  double rate = 0.0, low = 0.0, high = 0.0;
};
Proportion wilson_interval(int k, int n);
/// The difference a/n - b/m of two proportions with its 95 % interval by Newcombe's hybrid score
/// method (his method 10, from the two Wilson intervals), in Proportion's fields.
Proportion difference_interval(int a, int n, int b, int m);

}  // namespace catchsim
