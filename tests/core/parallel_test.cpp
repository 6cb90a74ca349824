#include "core/parallel.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <mutex>
#include <thread>
#include <vector>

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

// Both phases see the same chunks, which cover [0, n) once between them and depend on n only
// (one chunk on one thread), and no after() starts before every before() is done.
TEST(Parallel, TwoPhaseChunksCoverTheRangeAndWaitForEachOther) {
  for (std::ptrdiff_t n : {0, 1, 3, 33, 100, 1000}) {
    std::vector<std::pair<std::ptrdiff_t, std::ptrdiff_t>> chunks_of_two_threads;
    for (int threads : {1, 2, 3, 5}) {
      ThreadScope scope(threads);
      std::vector<int> before_hits(static_cast<std::size_t>(n), 0), after_hits(before_hits);
      std::mutex m;
      std::vector<std::pair<std::ptrdiff_t, std::ptrdiff_t>> before_chunks, after_chunks;
      std::atomic<int> early{0};
      parallel_chunks_two_phase(
          n,
          [&](std::ptrdiff_t lo, std::ptrdiff_t hi) {
            for (std::ptrdiff_t i = lo; i < hi; ++i) before_hits[static_cast<std::size_t>(i)]++;
            // The first chunk finishes late: without the wait the others' after() would
            // start before it.
            if (lo == 0 && threads > 1) std::this_thread::sleep_for(std::chrono::milliseconds(2));
            std::lock_guard lock(m);
            before_chunks.emplace_back(lo, hi);
          },
          [&](std::ptrdiff_t lo, std::ptrdiff_t hi) {
            {
              std::lock_guard lock(m);
              if (std::find(before_chunks.begin(), before_chunks.end(), std::make_pair(lo, hi)) == before_chunks.end() ||
                  !std::any_of(before_chunks.begin(), before_chunks.end(), [](const auto& c) { return c.first == 0; }))
                early++;  // its own or the first before() still to come
              after_chunks.emplace_back(lo, hi);
            }
            for (std::ptrdiff_t i = lo; i < hi; ++i) {
              const auto k = static_cast<std::size_t>(i);
              after_hits[k] += 1 + before_hits[k];
            }
          });
      std::sort(before_chunks.begin(), before_chunks.end());
      std::sort(after_chunks.begin(), after_chunks.end());
      EXPECT_EQ(before_chunks, after_chunks);
      EXPECT_EQ(early.load(), 0) << threads << " threads, n = " << n;
      if (threads == 1) {
        EXPECT_EQ(before_chunks.size(), 1u);
      } else if (threads == 2) {
        chunks_of_two_threads = before_chunks;
      } else {
        EXPECT_EQ(before_chunks, chunks_of_two_threads) << "chunks depend on n only, n = " << n;
      }
      for (std::ptrdiff_t i = 0; i < n; ++i) {
        ASSERT_EQ(before_hits[static_cast<std::size_t>(i)], 1);
        ASSERT_EQ(after_hits[static_cast<std::size_t>(i)], 2);  // after() once, on its before()'s index
      }
    }
  }
}

}  // namespace
}  // namespace lumiflow
