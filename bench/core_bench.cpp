// Core building blocks: random numbers, hashing, Fresnel, deterministic reductions.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <thread>
#include <vector>

#include "core/parallel.h"
#include "core/rng.h"
#include "harness/sha256.h"
#include "render/optics/fresnel.h"

namespace {

void BM_RngUniform(benchmark::State& state) {
  lumiflow::Rng rng(1, {2, 3});
  double s = 0;
  for (auto _ : state) s += rng.uniform();
  benchmark::DoNotOptimize(s);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RngUniform);

void BM_RngStreamSetup(benchmark::State& state) {
  std::uint64_t i = 0;
  for (auto _ : state) {
    lumiflow::Rng rng(7, {i++, 11});
    benchmark::DoNotOptimize(rng.next_u32());
  }
}
BENCHMARK(BM_RngStreamSetup);

void BM_FresnelDielectric(benchmark::State& state) {
  double c = 0.0, s = 0.0;
  for (auto _ : state) {
    s += lumiflow::render::fresnel_dielectric(c, 1.0, 1.5);
    c = c > 1.0 ? 0.0 : c + 1e-3;
  }
  benchmark::DoNotOptimize(s);
}
BENCHMARK(BM_FresnelDielectric);

void BM_DeterministicSum(benchmark::State& state) {
  const auto n = static_cast<std::ptrdiff_t>(state.range(0));
  lumiflow::ThreadScope threads(static_cast<int>(state.range(1)));
  for (auto _ : state)
    benchmark::DoNotOptimize(lumiflow::deterministic_sum<double>(n, [](std::ptrdiff_t i) { return 1.0 / double(i + 1); }));
  state.SetItemsProcessed(state.iterations() * n);
  state.counters["elements"] = double(n);  // deterministic counter
}
BENCHMARK(BM_DeterministicSum)->Args({1 << 20, 1})->Args({1 << 20, 2})->ArgNames({"n", "threads"});

// What two threads can give on this machine, as the floor and ceiling of the grid steps'
// speed-ups (README, "Why the grids do not scale"):
//  - BM_ForkJoin: one parallel_for of no work, i.e. one loop handed to the pool and back
//    (a grid step of 100² opens about 170);
//  - BM_SmallLoop: one parallel_for over 64 rows of 128 doubles (a coarse multigrid level's
//    size), the hand-off with a little work in it;
//  - BM_CoreRoundTrip: one cache line passed to the other core and back (two std::threads
//    spinning on an atomic), the least any cross-thread hand-off costs;
//  - BM_StreamingStencil: a 3-point stencil over n doubles, the kind of loop a grid step
//    is made of; its 2-thread speed-up is what shared memory bandwidth allows.
void BM_ForkJoin(benchmark::State& state) {
  lumiflow::ThreadScope threads(static_cast<int>(state.range(0)));
  std::vector<double> slots(16, 0.0);  // two slots a cache line apart
  for (auto _ : state) {
    lumiflow::parallel_for(2, [&](std::ptrdiff_t i) { slots[static_cast<std::size_t>(i * 8)] += 1.0; });
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ForkJoin)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMicrosecond);

void BM_SmallLoop(benchmark::State& state) {
  lumiflow::ThreadScope threads(static_cast<int>(state.range(0)));
  constexpr std::ptrdiff_t kRows = 64, kRow = 128;
  std::vector<double> x(kRows * kRow, 1.0), y(x.size(), 0.0);
  for (auto _ : state) {
    lumiflow::parallel_for(kRows, [&](std::ptrdiff_t r) {
      for (std::ptrdiff_t i = r * kRow; i < (r + 1) * kRow; ++i) y[static_cast<std::size_t>(i)] = 0.5 * x[static_cast<std::size_t>(i)] + 1.0;
    });
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kRows * kRow);
}
BENCHMARK(BM_SmallLoop)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMicrosecond);

void BM_CoreRoundTrip(benchmark::State& state) {
  alignas(64) std::atomic<std::int64_t> ball{0};
  std::atomic<bool> stop{false};
  std::thread partner([&] {
    std::int64_t seen = 0;
    while (!stop.load(std::memory_order_relaxed)) {
      const std::int64_t v = ball.load(std::memory_order_acquire);
      if (v != seen && (v & 1)) {
        ball.store(v + 1, std::memory_order_release);
        seen = v + 1;
      }
    }
  });
  std::int64_t v = 0;
  for (auto _ : state) {
    ball.store(++v, std::memory_order_release);  // odd: the partner's turn
    while (ball.load(std::memory_order_acquire) != v + 1) {}
    ++v;
  }
  stop = true;
  partner.join();
  state.SetLabel("needs two free cores");
}
BENCHMARK(BM_CoreRoundTrip)->Unit(benchmark::kMicrosecond)->UseRealTime();

// BM_StreamingStencil with range(2) = 1 hands out chunks of 16 rows dynamically instead
// (parallel_for_dynamic): that evens out unequal cores, but moves rows between their caches.
void BM_StreamingStencil(benchmark::State& state) {
  const auto n = static_cast<std::ptrdiff_t>(state.range(0));
  lumiflow::ThreadScope threads(static_cast<int>(state.range(1)));
  const bool dynamic = state.range(2) == 1;
  std::vector<double> x(static_cast<std::size_t>(n), 1.0), b(x.size(), 2.0), y(x.size(), 0.0);
  constexpr std::ptrdiff_t kRow = 64;  // rows of 64, as the grid loops go row by row
  const std::ptrdiff_t rows_per_chunk = dynamic ? 16 : 1;
  auto chunk = [&](std::ptrdiff_t c) {
    const std::ptrdiff_t lo = std::max<std::ptrdiff_t>(1, c * rows_per_chunk * kRow);
    const std::ptrdiff_t hi = std::min(n - 1, (c + 1) * rows_per_chunk * kRow);
    for (std::ptrdiff_t i = lo; i < hi; ++i) y[i] = 2.0 * x[i] - x[i - 1] - x[i + 1] - b[i];
  };
  const std::ptrdiff_t chunks = (n / kRow + rows_per_chunk - 1) / rows_per_chunk;
  for (auto _ : state) {
    if (dynamic) lumiflow::parallel_for_dynamic(chunks, chunk);
    else lumiflow::parallel_for(chunks, chunk);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * n);
  state.counters["cells"] = double(n);
}
BENCHMARK(BM_StreamingStencil)
    ->ArgsProduct({{10000, 65536, 262144, 2097152}, {1, 2}, {0}})
    ->ArgsProduct({{65536, 262144}, {2}, {1}})
    ->ArgNames({"n", "threads", "dynamic"})
    ->UseRealTime();

void BM_Sha256(benchmark::State& state) {
  const std::string data(static_cast<std::size_t>(state.range(0)), 'x');
  for (auto _ : state) benchmark::DoNotOptimize(lumiflow::sha256_hex(data));
  state.SetBytesProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_Sha256)->Arg(4096);

}  // namespace
