// Loops over grid data through core/parallel.h, run on one thread when the work is small:
// an OpenMP fork/join costs microseconds (milliseconds when the cores are oversubscribed),
// more than a coarse multigrid level needs. The threshold was measured on the idle 2-core
// machine (bench/euler): at 8192 cells the seed's 12×36×36 step runs 1.26× faster on 2 threads
// and 256² 1.33×; at 32768 they lost most of that (1.02×, 1.24×). Smaller 2D grids step on one
// thread altogether (SmokeParams::serial_cells). Both paths give the same bits: loop bodies
// write disjoint slots, and blocked_sum associates exactly as deterministic_sum does (fixed
// blocks summed in order).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>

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

template <class F>
double blocked_sum(std::ptrdiff_t n, F&& f) {
  if (n >= kParallelCells) return deterministic_sum<double>(n, f);
  double total = 0.0;
  for (std::ptrdiff_t b = 0; b < n; b += kReductionBlock) {
    double s = 0.0;
    const std::ptrdiff_t end = std::min(n, b + kReductionBlock);
    for (std::ptrdiff_t i = b; i < end; ++i) s += f(i);
    total += s;
  }
  return total;
}

template <class F>
double blocked_max(std::ptrdiff_t n, F&& f, double lowest) {
  if (n >= kParallelCells) return parallel_max<double>(n, f, lowest);
  double m = lowest;
  for (std::ptrdiff_t i = 0; i < n; ++i) m = std::max(m, static_cast<double>(f(i)));
  return m;
}

}  // namespace lumiflow::euler
