// Deterministic parallel loops on the process's thread pool (core/thread_pool.h). Results
// never depend on the thread count or on which thread runs what:
//  - parallel_for writes each index's result into its own slot;
//  - deterministic_sum splits [0, n) into fixed-size blocks (independent of threads), sums
//    each block serially and then adds the block sums in order, so floating-point
//    reductions give the same bits with 1 thread or 2;
//  - parallel_max is exact in any order.
// A loop is split into chunks that depend only on its size; the threads that are running take
// them, and the loop ends when every chunk is done, not when every thread has arrived (a thread
// whose core another process holds is not waited for). A loop inside a loop's body runs inline.
#pragma once
#include <algorithm>
#include <cstddef>
#include <vector>

#include "core/thread_pool.h"

namespace lumiflow {

// Sets this thread's loop thread count for the lifetime of the scope, then restores it.
class ThreadScope {
 public:
  explicit ThreadScope(int threads) : previous_(max_threads()) {
    if (threads > 0) set_max_threads(threads);
  }
  ~ThreadScope() { set_max_threads(previous_); }
  ThreadScope(const ThreadScope&) = delete;
  ThreadScope& operator=(const ThreadScope&) = delete;

 private:
  int previous_;
};

// True where the loops below run on the calling thread alone (one thread, or inside a loop's
// body): they then skip the pool altogether. The results are the same either way.
inline bool single_threaded() { return max_threads() == 1 || inside_parallel_region(); }

// The chunks of a loop over n indices: at most kLoopChunks, a function of n only. Enough that a
// thread's last chunk is a small part of its work (a thread that falls behind leaves little to
// wait for), few enough that taking one (a compare-and-swap) costs nothing next to it.
inline constexpr std::ptrdiff_t kLoopChunks = 64;

namespace detail {

// body(c) for every chunk c of [0, chunks) on the pool.
template <class Body>
void run_chunks(std::ptrdiff_t chunks, Body& body) {
  ThreadPool::instance().run(
      chunks, max_threads(), [](void* b, std::ptrdiff_t c) { (*static_cast<Body*>(b))(c); },
      const_cast<void*>(static_cast<const void*>(&body)));
}

// Chunk c of `chunks` equal parts of [0, n).
inline std::ptrdiff_t part_begin(std::ptrdiff_t n, std::ptrdiff_t chunks, std::ptrdiff_t c) { return n * c / chunks; }

}  // namespace detail

template <class F>
void parallel_for(std::ptrdiff_t n, F&& f) {
  if (single_threaded() || n <= 1) {
    for (std::ptrdiff_t i = 0; i < n; ++i) f(i);
    return;
  }
  const std::ptrdiff_t chunks = std::min(n, kLoopChunks);
  auto body = [&](std::ptrdiff_t c) {
    const std::ptrdiff_t end = detail::part_begin(n, chunks, c + 1);
    for (std::ptrdiff_t i = detail::part_begin(n, chunks, c); i < end; ++i) f(i);
  };
  detail::run_chunks(chunks, body);
}

// One index per chunk, for unbalanced work (e.g. render tiles); still deterministic as long
// as f(i) depends only on i.
template <class F>
void parallel_for_dynamic(std::ptrdiff_t n, F&& f) {
  if (single_threaded() || n <= 1) {
    for (std::ptrdiff_t i = 0; i < n; ++i) f(i);
    return;
  }
  auto body = [&](std::ptrdiff_t i) { f(i); };
  detail::run_chunks(n, body);
}

// [0, n) split into chunks of kTwoPhaseChunk layers or more (at most kTwoPhaseChunks of them,
// a function of n only): before(lo, hi) on every chunk, then, once every before() is done,
// after(lo, hi) on the same chunks. The callers' results do not depend on the chunks (the
// layer sweeps of euler/grid/loops.h). With one thread, before(0, n) then after(0, n).
inline constexpr std::ptrdiff_t kTwoPhaseChunk = 32, kTwoPhaseChunks = 8;

template <class Before, class After>
void parallel_chunks_two_phase(std::ptrdiff_t n, Before&& before, After&& after) {
  if (single_threaded() || n <= kTwoPhaseChunk) {
    before(std::ptrdiff_t{0}, n);
    after(std::ptrdiff_t{0}, n);
    return;
  }
  const std::ptrdiff_t length = std::max(kTwoPhaseChunk, (n + kTwoPhaseChunks - 1) / kTwoPhaseChunks);
  const std::ptrdiff_t chunks = (n + length - 1) / length;
  auto first = [&](std::ptrdiff_t c) { before(c * length, std::min(n, (c + 1) * length)); };
  auto second = [&](std::ptrdiff_t c) { after(c * length, std::min(n, (c + 1) * length)); };
  detail::run_chunks(chunks, first);
  detail::run_chunks(chunks, second);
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
  if (single_threaded() || blocks <= 1) {  // the same blocks, added in the same order
    for (std::ptrdiff_t b = 0; b < blocks; ++b) total += block_sum(b);
    return total;
  }
  std::vector<T> partial(static_cast<std::size_t>(blocks), zero);
  parallel_for(blocks, [&](std::ptrdiff_t b) { partial[static_cast<std::size_t>(b)] = block_sum(b); });
  for (const T& s : partial) total += s;
  return total;
}

// Maximum of f(i) over [0, n) (max is associative and exact, so any order works; a NaN is
// ignored, as `v > m` is false for it).
template <class T, class F>
T parallel_max(std::ptrdiff_t n, F&& f, T lowest) {
  auto range_max = [&](std::ptrdiff_t lo, std::ptrdiff_t hi) {
    T m = lowest;
    for (std::ptrdiff_t i = lo; i < hi; ++i) {
      const T v = f(i);
      if (v > m) m = v;
    }
    return m;
  };
  if (single_threaded() || n <= 1) return range_max(0, n);
  const std::ptrdiff_t chunks = std::min(n, kLoopChunks);
  std::vector<T> partial(static_cast<std::size_t>(chunks), lowest);
  auto body = [&](std::ptrdiff_t c) {
    partial[static_cast<std::size_t>(c)] = range_max(detail::part_begin(n, chunks, c), detail::part_begin(n, chunks, c + 1));
  };
  detail::run_chunks(chunks, body);
  T m = lowest;
  for (const T& v : partial)
    if (v > m) m = v;
  return m;
}

}  // namespace lumiflow
