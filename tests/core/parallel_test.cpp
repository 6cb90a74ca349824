#include "core/parallel.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "core/rng.h"

namespace lumiflow {
namespace {

double sum_with_threads(int threads, std::ptrdiff_t n) {
  ThreadScope scope(threads);
  // Terms of very different magnitude: any change of association order changes the bits.
  return deterministic_sum<double>(n, [](std::ptrdiff_t i) {
    Rng r(3, {static_cast<std::uint64_t>(i)});
    return std::ldexp(r.uniform(), static_cast<int>(i % 60) - 30);
  });
}

TEST(Parallel, DeterministicSumHasTheSameBitsForOneAndTwoThreads) {
  for (std::ptrdiff_t n : {1, 4095, 4096, 4097, 100000}) {
    const double a = sum_with_threads(1, n), b = sum_with_threads(2, n);
    EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0) << "n = " << n;
  }
}

TEST(Parallel, ThreadScopeSetsAndRestores) {
  const int before = max_threads();
  {
    ThreadScope scope(1);
    EXPECT_EQ(max_threads(), 1);
  }
  EXPECT_EQ(max_threads(), before);
}

TEST(Parallel, ParallelForVisitsEveryIndexOnce) {
  ThreadScope scope(2);
  std::vector<int> hits(10007, 0);
  parallel_for(static_cast<std::ptrdiff_t>(hits.size()), [&](std::ptrdiff_t i) { hits[static_cast<std::size_t>(i)]++; });
  for (int h : hits) ASSERT_EQ(h, 1);
  EXPECT_EQ(parallel_max<double>(100, [](std::ptrdiff_t i) { return double((i * 37) % 100); }, -1.0), 99.0);
}

}  // namespace
}  // namespace lumiflow
