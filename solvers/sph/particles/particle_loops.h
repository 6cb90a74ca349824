// Loops over particles through core/parallel.h, run serially below a grain size: forking
// threads for a loop over a few thousand particles costs more than the loop, and on a busy
// two-core machine OpenMP's spinning barriers make it many times slower (measured: block2d
// at 1600 particles, 0.65 µs per particle-step serial, 5.1 µs with 2 spinning threads under
// load). The choice depends only on n, never on the thread count, and the serial sum uses
// deterministic_sum's blocking, so the bits are the same for 1 and 2 threads either way.
#pragma once
#include <cstddef>
#include <vector>

#include "core/parallel.h"

namespace lumiflow::sph {

inline constexpr std::ptrdiff_t kParallelGrain = 4096;

template <class F>
void for_each_particle(std::ptrdiff_t n, F&& f) {
  if (n < kParallelGrain) {
    for (std::ptrdiff_t i = 0; i < n; ++i) f(i);
  } else {
    parallel_for(n, f);
  }
}

template <class T, class F>
T particle_sum(std::ptrdiff_t n, F&& f, T zero = T{}) {
  if (n >= kParallelGrain) return deterministic_sum<T>(n, f, zero);
  // One block (n < kReductionBlock = kParallelGrain): the same association as deterministic_sum.
  static_assert(kParallelGrain <= kReductionBlock, "the serial sum must be one reduction block");
  T s = zero;
  for (std::ptrdiff_t i = 0; i < n; ++i) s += f(i);
  T total = zero;
  total += s;
  return total;
}

template <class T, class F>
T particle_max(std::ptrdiff_t n, F&& f, T lowest) {
  if (n >= kParallelGrain) return parallel_max<T>(n, f, lowest);
  T m = lowest;
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const T v = f(i);
    if (v > m) m = v;
  }
  return m;
}

}  // namespace lumiflow::sph
