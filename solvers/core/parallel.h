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

// With one thread the loops below run without opening an OpenMP region: a region costs
// about 1.2 µs even with one thread (libgomp, development machine), and a 100² smoke step
// opens about 170 of them. The results are the same either way.
inline bool single_threaded() { return omp_get_max_threads() == 1; }

template <class F>
void parallel_for(std::ptrdiff_t n, F&& f) {
  if (single_threaded()) {
    for (std::ptrdiff_t i = 0; i < n; ++i) f(i);
    return;
  }
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) f(i);
}

// Dynamic scheduling for unbalanced work (e.g. render tiles); still deterministic as long
// as f(i) depends only on i.
template <class F>
void parallel_for_dynamic(std::ptrdiff_t n, F&& f) {
  if (single_threaded()) {
    for (std::ptrdiff_t i = 0; i < n; ++i) f(i);
    return;
  }
#pragma omp parallel for schedule(dynamic, 1)
  for (std::ptrdiff_t i = 0; i < n; ++i) f(i);
}

// [0, n) split into one contiguous chunk per thread (thread t of T gets [n·t/T, n·(t+1)/T)):
// before(lo, hi) on every chunk, a barrier, then after(lo, hi) on the same chunks, in one
// parallel region (a barrier costs less than the second fork/join that two loops would open).
// With one thread, before(0, n) then after(0, n).
template <class Before, class After>
void parallel_chunks_two_phase(std::ptrdiff_t n, Before&& before, After&& after) {
  if (single_threaded()) {
    before(std::ptrdiff_t{0}, n);
    after(std::ptrdiff_t{0}, n);
    return;
  }
#pragma omp parallel
  {
    const std::ptrdiff_t t = omp_get_thread_num(), threads = omp_get_num_threads();
    const std::ptrdiff_t lo = n * t / threads, hi = n * (t + 1) / threads;
    before(lo, hi);
#pragma omp barrier
    after(lo, hi);
  }
}

inline constexpr std::ptrdiff_t kReductionBlock = 4096;

// Sum of f(i) over [0, n) with a thread-count-independent association order.
template <class T, class F>
T deterministic_sum(std::ptrdiff_t n, F&& f, T zero = T{}) {
  const std::ptrdiff_t blocks = (n + kReductionBlock - 1) / kReductionBlock;
  auto block_sum = [&](std::ptrdiff_t b) {
    T s = zero;
    const std::ptrdiff_t end = (b + 1) * kReductionBlock < n ? (b + 1) * kReductionBlock : n;
    for (std::ptrdiff_t i = b * kReductionBlock; i < end; ++i) s += f(i);
    return s;
  };
  T total = zero;
  if (single_threaded()) {  // the same blocks, added in the same order
    for (std::ptrdiff_t b = 0; b < blocks; ++b) total += block_sum(b);
    return total;
  }
  std::vector<T> partial(static_cast<std::size_t>(blocks), zero);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t b = 0; b < blocks; ++b) partial[static_cast<std::size_t>(b)] = block_sum(b);
  for (const T& s : partial) total += s;
  return total;
}

// Maximum of f(i) over [0, n) (max is associative and exact, so any order works).
template <class T, class F>
T parallel_max(std::ptrdiff_t n, F&& f, T lowest) {
  T m = lowest;
  if (single_threaded()) {
    for (std::ptrdiff_t i = 0; i < n; ++i) {
      const T v = f(i);
      if (v > m) m = v;
    }
    return m;
  }
#pragma omp parallel for schedule(static) reduction(max : m)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const T v = f(i);
    if (v > m) m = v;
  }
  return m;
}

}  // namespace lumiflow
