// Loops over grid data through core/parallel.h, run on one thread when the work is small:
// an OpenMP fork/join costs microseconds (milliseconds when the cores are oversubscribed),
// more than a coarse multigrid level needs. The threshold was measured on the idle 2-core
// machine (bench/euler): at 8192 cells the seed's 12×36×36 step runs 1.26× faster on 2 threads
// and 256² 1.33×; at 32768 they lost most of that (1.02×, 1.24×). Smaller 2D grids step on one
// thread altogether (SmokeParams::serial_cells). Both paths give the same bits: loop bodies
// write disjoint slots, and blocked_sum's association is fixed (below), whatever the threads.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "core/parallel.h"

namespace lumiflow::euler {

inline constexpr std::ptrdiff_t kParallelCells = 8192;

// f(i) for i in [0, n); `work` is the number of cells the whole loop touches.
template <class F>
void maybe_parallel_for(std::ptrdiff_t n, std::ptrdiff_t work, F&& f) {
  if (work < kParallelCells) {
    for (std::ptrdiff_t i = 0; i < n; ++i) f(i);
  } else {
    parallel_for(n, f);
  }
}

// Sums of f(i) in one fixed association, for any thread count: blocks of kReductionBlock
// indices added in order; inside a block, index i goes to partial sum i mod kSumLanes (in
// index order) and the partial sums are added pairwise. The partial sums are independent
// chains, so a block sums at the adder's throughput and vectorises; one chain, as a plain
// loop has it, waits for each addition (a 64³ dot product took 0.3 ms that way).
inline constexpr int kSumLanes = 8;

template <class F>
double lane_block_sum(std::ptrdiff_t begin, std::ptrdiff_t end, F& f) {
  double s[kSumLanes] = {};
  std::ptrdiff_t i = begin;
  for (; i + kSumLanes <= end; i += kSumLanes)
    for (int l = 0; l < kSumLanes; ++l) s[l] += f(i + l);
  for (int l = 0; i < end; ++i, ++l) s[l] += f(i);
  for (int w = 1; w < kSumLanes; w *= 2)  // ((s0 + s1) + (s2 + s3)) + ((s4 + s5) + (s6 + s7))
    for (int l = 0; l < kSumLanes; l += 2 * w) s[l] += s[l + w];
  return s[0];
}

template <class F>
double blocked_sum(std::ptrdiff_t n, F&& f) {
  const std::ptrdiff_t blocks = (n + kReductionBlock - 1) / kReductionBlock;
  auto block = [&](std::ptrdiff_t b) { return lane_block_sum(b * kReductionBlock, std::min(n, (b + 1) * kReductionBlock), f); };
  double total = 0.0;
  if (n < kParallelCells || single_threaded()) {
    for (std::ptrdiff_t b = 0; b < blocks; ++b) total += block(b);
    return total;
  }
  std::vector<double> partial(static_cast<std::size_t>(blocks));
  parallel_for(blocks, [&](std::ptrdiff_t b) { partial[static_cast<std::size_t>(b)] = block(b); });
  for (double p : partial) total += p;
  return total;
}

// Maximum of f(i) (NaN ignored, as std::max(m, NaN) ignores it), in the blocks and lanes of
// blocked_sum: the same value in any order for the non-negative values it is used for (no
// −0 to tell from +0), with eight independent chains instead of one.
template <class F>
double lane_block_max(std::ptrdiff_t begin, std::ptrdiff_t end, F& f, double lowest) {
  double m[kSumLanes];
  for (double& x : m) x = lowest;
  std::ptrdiff_t i = begin;
  for (; i + kSumLanes <= end; i += kSumLanes)
    for (int l = 0; l < kSumLanes; ++l) {
      const double v = f(i + l);
      m[l] = v > m[l] ? v : m[l];
    }
  for (int l = 0; i < end; ++i, ++l) {
    const double v = f(i);
    m[l] = v > m[l] ? v : m[l];
  }
  double r = lowest;
  for (double x : m) r = x > r ? x : r;
  return r;
}

template <class F>
double blocked_max(std::ptrdiff_t n, F&& f, double lowest) {
  const std::ptrdiff_t blocks = (n + kReductionBlock - 1) / kReductionBlock;
  auto block = [&](std::ptrdiff_t b) {
    return lane_block_max(b * kReductionBlock, std::min(n, (b + 1) * kReductionBlock), f, lowest);
  };
  double m = lowest;
  if (n < kParallelCells || single_threaded()) {
    for (std::ptrdiff_t b = 0; b < blocks; ++b) m = std::max(m, block(b));
    return m;
  }
  std::vector<double> partial(static_cast<std::size_t>(blocks));
  parallel_for(blocks, [&](std::ptrdiff_t b) { partial[static_cast<std::size_t>(b)] = block(b); });
  for (double p : partial) m = std::max(m, p);
  return m;
}

}  // namespace lumiflow::euler
