#include "core/rng.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

namespace lumiflow {
namespace {

TEST(Rng, SameIndicesGiveSameStream) {
  Rng a(42, {3, 7}), b(42, {3, 7});
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.next_u32(), b.next_u32());
}

TEST(Rng, DifferentIndicesGiveDifferentStreams) {
  // Neighbouring pixels and samples must not share or shift streams.
  std::set<std::uint32_t> first;
  for (std::uint64_t p = 0; p < 64; ++p)
    for (std::uint64_t s = 0; s < 64; ++s) first.insert(Rng(1, {p, s}).next_u32());
  EXPECT_GT(first.size(), 4090u);  // 4096 streams; a 32-bit collision or two is allowed
  Rng a(1, {1, 2}), b(1, {2, 1});
  EXPECT_NE(a.next_u32(), b.next_u32());
}

TEST(Rng, UniformIsInUnitIntervalWithCorrectMoments) {
  Rng r(9, {});
  const int n = 200000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum2 += u * u;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  // Standard error of the mean is sqrt(1/12/n) ~ 6.5e-4: allow 5 sigma.
  EXPECT_NEAR(mean, 0.5, 5 * std::sqrt(1.0 / 12 / n));
  EXPECT_NEAR(var, 1.0 / 12, 2e-3);
}

TEST(Rng, HistogramPassesChiSquare) {
  Rng r(5, {11});
  const int bins = 64, n = 64000;
  std::vector<int> count(bins, 0);
  for (int i = 0; i < n; ++i) ++count[static_cast<int>(r.uniform() * bins)];
  double chi2 = 0;
  const double expected = double(n) / bins;
  for (int c : count) chi2 += (c - expected) * (c - expected) / expected;
  // 63 degrees of freedom: the 99.9% quantile is about 103.4.
  EXPECT_LT(chi2, 103.4);
}

}  // namespace
}  // namespace lumiflow
