// Deterministic parallel loops (OpenMP). Results never depend on the thread count:
//  - parallel_for writes each index's result into its own slot;
//  - deterministic_sum splits [0, n) into fixed-size blocks (independent of threads), sums
//    each block serially and then adds the block sums in order, so floating-point
//    reductions give the same bits with 1 thread or 2.
#pragma once
#include <omp.h>

#include <cstddef>
#include <vector>

namespace lumiflow {

// Sets the OpenMP thread count for the lifetime of the scope, then restores it.
class ThreadScope {
 public:
  explicit ThreadScope(int threads) : previous_(omp_get_max_threads()) {
    if (threads > 0) omp_set_num_threads(threads);
  }
  ~ThreadScope() { omp_set_num_threads(previous_); }
  ThreadScope(const ThreadScope&) = delete;
  ThreadScope& operator=(const ThreadScope&) = delete;

 private:
  int previous_;
};

inline int max_threads() { return omp_get_max_threads(); }

template <class F>
void parallel_for(std::ptrdiff_t n, F&& f) {
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) f(i);
}

// Dynamic scheduling for unbalanced work (e.g. render tiles); still deterministic as long
// as f(i) depends only on i.
template <class F>
void parallel_for_dynamic(std::ptrdiff_t n, F&& f) {
#pragma omp parallel for schedule(dynamic, 1)
  for (std::ptrdiff_t i = 0; i < n; ++i) f(i);
}

inline constexpr std::ptrdiff_t kReductionBlock = 4096;

// Sum of f(i) over [0, n) with a thread-count-independent association order.
template <class T, class F>
T deterministic_sum(std::ptrdiff_t n, F&& f, T zero = T{}) {
  const std::ptrdiff_t blocks = (n + kReductionBlock - 1) / kReductionBlock;
  std::vector<T> partial(static_cast<std::size_t>(blocks), zero);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t b = 0; b < blocks; ++b) {
    T s = zero;
    const std::ptrdiff_t end = (b + 1) * kReductionBlock < n ? (b + 1) * kReductionBlock : n;
    for (std::ptrdiff_t i = b * kReductionBlock; i < end; ++i) s += f(i);
    partial[static_cast<std::size_t>(b)] = s;
  }
  T total = zero;
  for (const T& s : partial) total += s;
  return total;
}

// Maximum of f(i) over [0, n) (max is associative and exact, so any order works).
template <class T, class F>
T parallel_max(std::ptrdiff_t n, F&& f, T lowest) {
  T m = lowest;
#pragma omp parallel for schedule(static) reduction(max : m)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const T v = f(i);
    if (v > m) m = v;
  }
  return m;
}

}  // namespace lumiflow
