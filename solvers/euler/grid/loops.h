// Loops over grid data through core/parallel.h, run on one thread when the work is small:
// a parallel loop costs microseconds (milliseconds when the cores are oversubscribed),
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

// f(lo, hi) on the blocks [lo, hi) of kReductionBlock indices of [0, n), on the threads.
template <class F>
void for_each_block(std::ptrdiff_t n, F&& f) {
  maybe_parallel_for((n + kReductionBlock - 1) / kReductionBlock, n, [&](std::ptrdiff_t b) {
    const std::ptrdiff_t lo = b * kReductionBlock;
    f(lo, std::min(n, lo + kReductionBlock));
  });
}

// to = from and v = value for whole grid vectors, block by block on the threads (a 64³ vector
// is 2.3 MB: a serial copy would leave the other core idle for a tenth of a ms).
inline void copy_vector(const std::vector<double>& from, std::vector<double>& to) {
  to.resize(from.size());
  for_each_block(static_cast<std::ptrdiff_t>(from.size()), [&](std::ptrdiff_t lo, std::ptrdiff_t hi) {
    std::copy(from.begin() + lo, from.begin() + hi, to.begin() + lo);
  });
}
inline void fill_vector(std::vector<double>& v, double value) {
  for_each_block(static_cast<std::ptrdiff_t>(v.size()), [&](std::ptrdiff_t lo, std::ptrdiff_t hi) {
    std::fill(v.begin() + lo, v.begin() + hi, value);
  });
}

// first(L) on every layer L of [0, layers), and second(L) on every layer once first has run on
// L − 1, L and L + 1: the two half sweeps of a red–black Gauss–Seidel sweep, whose second colour
// on a layer reads the first colour of that layer and of the two beside it. One pass, second
// lagging a layer behind first, so a layer is still in cache when its second half comes; on
// several threads each chunk of layers leaves its two end layers, whose neighbours another
// thread updates, until after a barrier. Each call's work is the same as in two separate
// passes, so the results are the same bits.
template <class First, class Second>
void layer_wavefront(std::ptrdiff_t layers, std::ptrdiff_t work, First&& first, Second&& second) {
  if (layers <= 0) return;
  if (work < kParallelCells || single_threaded()) {
    for (std::ptrdiff_t L = 0; L < layers; ++L) {
      first(L);
      if (L > 0) second(L - 1);
    }
    second(layers - 1);
    return;
  }
  parallel_chunks_two_phase(
      layers,
      [&](std::ptrdiff_t lo, std::ptrdiff_t hi) {
        for (std::ptrdiff_t L = lo; L < hi; ++L) {
          first(L);
          if (L - 1 > lo) second(L - 1);  // L − 2 ≥ lo: its three first halves are this thread's
        }
      },
      [&](std::ptrdiff_t lo, std::ptrdiff_t hi) {
        if (hi > lo) second(lo);
        if (hi - 1 > lo) second(hi - 1);
      });
}

// Reductions of f(i) over [0, n) in one fixed association, for any thread count: blocks of
// kReductionBlock indices combined in order; inside a block, index i goes to partial result
// i mod kSumLanes (in index order) and the partials are combined pairwise, ((p0 ∘ p1) ∘ (p2 ∘
// p3)) ∘ ((p4 ∘ p5) ∘ (p6 ∘ p7)). The partials are independent chains, so a block reduces at
// the adder's throughput and vectorises; one chain, as a plain loop has it, waits for each
// operation (a 64³ dot product took 0.3 ms that way).
inline constexpr int kSumLanes = 8;

template <class F, class Op>
double lane_block_reduce(std::ptrdiff_t begin, std::ptrdiff_t end, F& f, double init, Op op) {
  double part[kSumLanes];
  for (double& x : part) x = init;
  std::ptrdiff_t i = begin;
  for (; i + kSumLanes <= end; i += kSumLanes)
    for (int l = 0; l < kSumLanes; ++l) part[l] = op(part[l], f(i + l));
  for (int l = 0; i < end; ++i, ++l) part[l] = op(part[l], f(i));
  for (int w = 1; w < kSumLanes; w *= 2)
    for (int l = 0; l < kSumLanes; l += 2 * w) part[l] = op(part[l], part[l + w]);
  return part[0];
}

template <class F, class Op>
double blocked_reduce(std::ptrdiff_t n, F& f, double init, Op op) {
  const std::ptrdiff_t blocks = (n + kReductionBlock - 1) / kReductionBlock;
  auto block = [&](std::ptrdiff_t b) {
    return lane_block_reduce(b * kReductionBlock, std::min(n, (b + 1) * kReductionBlock), f, init, op);
  };
  double total = init;
  if (n < kParallelCells || single_threaded()) {
    for (std::ptrdiff_t b = 0; b < blocks; ++b) total = op(total, block(b));
    return total;
  }
  std::vector<double> partial(static_cast<std::size_t>(blocks));
  parallel_for(blocks, [&](std::ptrdiff_t b) { partial[static_cast<std::size_t>(b)] = block(b); });
  for (double p : partial) total = op(total, p);
  return total;
}

template <class F>
double blocked_sum(std::ptrdiff_t n, F&& f) {
  return blocked_reduce(n, f, 0.0, [](double a, double b) { return a + b; });
}

// Maximum of f(i), NaN ignored (as std::max(m, NaN) ignores it). The lanes do not change the
// value for the non-negative values it is used for (no −0 to tell from +0).
template <class F>
double blocked_max(std::ptrdiff_t n, F&& f, double lowest) {
  return blocked_reduce(n, f, lowest, [](double m, double v) { return v > m ? v : m; });
}

}  // namespace lumiflow::euler
