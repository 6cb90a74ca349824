// Loops over particles through core/parallel.h, run serially below a grain size: handing a
// loop over a few thousand particles to other threads costs more than the loop (measured with
// OpenMP's spinning barriers on a busy two-core machine: block2d at 1600 particles, 0.65 µs
// per particle-step serial, 5.1 µs with 2 threads). The choice depends only on n, never on the
// thread count, and the serial sum uses deterministic_sum's blocking, so the bits are the same
// for 1 and 2 threads either way.
//
// The passes of a step go through for_each_particle_chunk: fixed chunks (a function of n
// only), each thread first works through its own contiguous share of them and then takes
// chunks from the end of the other threads' shares (the pool's order, core/thread_pool.h).
// Why (measured on the 2-core machine, bench/sph): the two cores' speeds differ by up to 40 %
// for minutes at a time (another machine's load on the host), so equal static halves wait for
// the slower core; dynamic scheduling balances but hands chunks out in random order, so the
// particles a core writes in one pass were read by the other core in the previous one and every
// cache line moves (the integrate pass took 2.3× longer with 2 threads than with 1). The
// owner-first order keeps a particle on the same core in every pass unless that core falls
// behind.
#pragma once
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <utility>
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

// Particles per chunk of for_each_particle_chunk and of the neighbour list's rows, a power of
// two from 64 to 1024 and a function of n only: about 64 chunks, so that the last chunk of a
// core is a small part of its work, and at least 64 particles, so that taking a chunk (one
// compare-and-swap) costs nothing next to it.
inline std::ptrdiff_t particle_chunk(std::ptrdiff_t n) {
  std::ptrdiff_t c = 64;
  while (c < 1024 && c < n / 64) c *= 2;
  return c;
}

// Calls f(c, b, e) for the chunks c = [b, e) of [0, n) of size `chunk`, each exactly once, on
// any thread: the caller writes per-particle or per-chunk results only, so they are the same
// for any thread count and any schedule. Serial below the grain size.
template <class F>
void for_each_particle_chunk(std::ptrdiff_t n, std::ptrdiff_t chunk, F&& f) {
  const std::ptrdiff_t chunks = (n + chunk - 1) / chunk;
  auto run = [&](std::ptrdiff_t c) { f(c, c * chunk, std::min(n, (c + 1) * chunk)); };
  if (n < kParallelGrain || single_threaded()) {
    for (std::ptrdiff_t c = 0; c < chunks; ++c) run(c);
    return;
  }
  lumiflow::detail::run_chunks(chunks, run);
}

// The passes of a step run over the chunks of the neighbour rows (particle_chunk), owner first:
// f(b, e) for each chunk [b, e) of the n particles; a pass that reduces writes one value per
// chunk (index b / chunk_size(n)) and adds them in chunk order after it.
inline std::size_t chunk_size(std::size_t n) { return static_cast<std::size_t>(particle_chunk(static_cast<std::ptrdiff_t>(n))); }
inline std::size_t chunk_count(std::size_t n) { return (n + chunk_size(n) - 1) / chunk_size(n); }
template <class F>
void for_each_chunk(std::size_t n, F&& f) {
  for_each_particle_chunk(static_cast<std::ptrdiff_t>(n), particle_chunk(static_cast<std::ptrdiff_t>(n)),
                          [&](std::ptrdiff_t, std::ptrdiff_t b, std::ptrdiff_t e) {
                            f(static_cast<std::size_t>(b), static_cast<std::size_t>(e));
                          });
}

// Per-chunk flags of a pass, OR-ed after it (a check, never a result).
inline bool any_set(const std::vector<std::uint8_t>& flags) {
  return std::find(flags.begin(), flags.end(), std::uint8_t{1}) != flags.end();
}

// One team of threads for a multi-pass loop over n particles (fewer hand-offs than one
// parallel_for per pass): f(t, nt) runs on each of the nt threads of the team, which split the
// work with team_slice and synchronise with team_barrier. The team is the threads that join
// at once (core/thread_pool.h: a thread that is late is not waited for, so nt may be less
// than max_threads()); below the grain size it is one thread. The caller keeps the results
// independent of nt (e.g. the counting sort).
template <class F>
void particle_team(std::ptrdiff_t n, F&& f) {
  if (n < kParallelGrain || single_threaded()) {
    f(0, 1);
    return;
  }
  ThreadPool::instance().run_team(
      max_threads(), [](void* g, int t, int nt) { (*static_cast<std::remove_reference_t<F>*>(g))(t, nt); },
      const_cast<void*>(static_cast<const void*>(&f)));
}

inline void team_barrier() { ThreadPool::team_barrier(); }

// The static slice [b, e) of [0, n) of thread t of nt (contiguous, sizes differing by ≤ 1).
inline std::pair<std::ptrdiff_t, std::ptrdiff_t> team_slice(std::ptrdiff_t n, int t, int nt) {
  const std::ptrdiff_t q = n / nt, r = n % nt;
  const std::ptrdiff_t b = t * q + std::min<std::ptrdiff_t>(t, r);
  return {b, b + q + (t < r ? 1 : 0)};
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
