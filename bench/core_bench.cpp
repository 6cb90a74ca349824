// Core building blocks: random numbers, hashing, Fresnel, deterministic reductions.
#include <benchmark/benchmark.h>

#include "core/parallel.h"
#include "core/rng.h"
#include "core/sha256.h"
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
BENCHMARK(BM_DeterministicSum)->Args({1 << 20, 1})->Args({1 << 20, 2});

void BM_Sha256(benchmark::State& state) {
  const std::string data(static_cast<std::size_t>(state.range(0)), 'x');
  for (auto _ : state) benchmark::DoNotOptimize(lumiflow::sha256_hex(data));
  state.SetBytesProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_Sha256)->Arg(4096);

}  // namespace
