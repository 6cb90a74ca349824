// Running mean and variance (Welford 1962), for Monte Carlo estimates and their errors.
#pragma once
#include <cmath>
#include <cstdint>

namespace lumiflow {

struct RunningStats {
  std::int64_t n = 0;
  double mean = 0.0;
  double m2 = 0.0;  // sum of squared deviations from the mean

  void add(double x) {
    ++n;
    const double d = x - mean;
    mean += d / static_cast<double>(n);
    m2 += d * (x - mean);
  }
  // Unbiased sample variance of one observation.
  double variance() const { return n > 1 ? m2 / static_cast<double>(n - 1) : 0.0; }
  // Variance of the mean estimate, and its standard error.
  double variance_of_mean() const { return n > 1 ? variance() / static_cast<double>(n) : 0.0; }
  double standard_error() const { return std::sqrt(variance_of_mean()); }
};

}  // namespace lumiflow
