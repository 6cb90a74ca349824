// Grid smoke: step time (and time per phase) of the plume on the seed's scenes and larger
// ones, and Poisson solve time to ‖r‖/‖b‖ ≤ 1e-6. Iteration counts are deterministic counters.
//
//   build/bin/lumiflow-bench-euler --benchmark_filter=Step      (steps, 1 and 2 threads, 1 per CPU)
//   build/bin/lumiflow-bench-euler --benchmark_filter=Poisson   (solves)
#include <benchmark/benchmark.h>
#include <sched.h>

#include <string>

#include "core/parallel.h"
#include "core/rng.h"
#include "euler/projection/poisson_solver.h"
#include "euler/smoke/smoke_solver.h"

namespace {
using namespace lumiflow;
using namespace lumiflow::euler;

template <int Dim>
void step_benchmark(benchmark::State& state, IVec<Dim> n, int threads, long long serial_cells = -1) {
  ThreadScope scope(threads);
  SmokeParams p;  // mgpcg to 1e-6, seed parameters
  p.serial_cells = serial_cells;
  SmokeSolver<Dim> s(seed_scene<Dim>(n), p);
  for (int k = 0; k < 30; ++k) s.step();  // a developed plume
  const auto before = s.phase_seconds();
  double iterations = 0;
  std::int64_t steps = 0;
  for (auto _ : state) {
    iterations += s.step().projection.poisson.iterations;
    ++steps;
  }
  const auto after = s.phase_seconds();
  for (int ph = 0; ph < kPhaseCount; ++ph)
    state.counters[std::string(phase_name(ph)) + "_ms"] =
        1e3 * (after[static_cast<std::size_t>(ph)] - before[static_cast<std::size_t>(ph)]) / static_cast<double>(steps);
  state.counters["mgpcg_iterations"] = iterations / static_cast<double>(steps);
  state.counters["cells"] = static_cast<double>(volume<Dim>(n));
}

void BM_Step2D(benchmark::State& state) {
  const int n = static_cast<int>(state.range(1));
  step_benchmark<2>(state, IVec<2>{n, n}, static_cast<int>(state.range(0)));
}
// The plume grows as it steps, and later steps cost more (the smoke box grows): a fixed
// number of steps after the same 30, so that 1 and 2 threads time the same steps.
BENCHMARK(BM_Step2D)->ArgsProduct({{1, 2}, {100, 128}})->ArgNames({"threads", "n"})->Iterations(200)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Step2D)->ArgsProduct({{1, 2}, {256}})->ArgNames({"threads", "n"})->Iterations(100)->Unit(benchmark::kMillisecond);

// The small 2D grids with their loops forced parallel (serial_cells = 0), which is what the
// default serial_cells of 2D avoids: compare with BM_Step2D/threads:1.
void BM_Step2DForcedParallel(benchmark::State& state) {
  const int n = static_cast<int>(state.range(1));
  step_benchmark<2>(state, IVec<2>{n, n}, static_cast<int>(state.range(0)), 0);
}
BENCHMARK(BM_Step2DForcedParallel)->ArgsProduct({{2}, {100, 128}})->ArgNames({"threads", "n"})->Iterations(200)->Unit(benchmark::kMillisecond);

void BM_Step3D(benchmark::State& state) {
  const int n = static_cast<int>(state.range(1));
  const int threads = static_cast<int>(state.range(0));
  if (n == 36) step_benchmark<3>(state, IVec<3>{12, 36, 36}, threads);  // the seed's 3D grid
  else step_benchmark<3>(state, IVec<3>(n), threads);
}
BENCHMARK(BM_Step3D)->ArgsProduct({{1, 2}, {36}})->ArgNames({"threads", "n"})->Iterations(100)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Step3D)->ArgsProduct({{1, 2}, {64}})->ArgNames({"threads", "n"})->Iterations(20)->Unit(benchmark::kMillisecond);

// The 64³ step on one thread pinned to CPU range(0). The two cores of a virtual machine need
// not run at the same speed (the host's other work can slow one), and with a static split the
// two threads wait for the slower core: t₂ ≥ t_slow/2, so against the fast core two threads
// give at most 2·t_fast/t_slow. Linux only; skipped where the CPU is not available.
class PinnedToCpu {
 public:
  explicit PinnedToCpu(int cpu) {
    ok_ = sched_getaffinity(0, sizeof previous_, &previous_) == 0;
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(cpu, &one);
    ok_ = ok_ && sched_setaffinity(0, sizeof one, &one) == 0;
  }
  ~PinnedToCpu() {
    if (ok_) sched_setaffinity(0, sizeof previous_, &previous_);
  }
  PinnedToCpu(const PinnedToCpu&) = delete;
  PinnedToCpu& operator=(const PinnedToCpu&) = delete;
  bool ok() const { return ok_; }

 private:
  cpu_set_t previous_;
  bool ok_ = false;
};

void BM_Step3DOnCpu(benchmark::State& state) {
  // One thread runs every loop inline (core/parallel.h), so no worker thread is created while
  // pinned (a new thread would inherit the one-CPU mask).
  PinnedToCpu pin(static_cast<int>(state.range(0)));
  if (!pin.ok()) {
    state.SkipWithError("CPU not available");
    return;
  }
  state.SetLabel("1 thread on CPU " + std::to_string(state.range(0)));
  step_benchmark<3>(state, IVec<3>(64), 1);
}
BENCHMARK(BM_Step3DOnCpu)->ArgsProduct({{0, 1}})->ArgNames({"cpu"})->Iterations(20)->Unit(benchmark::kMillisecond);

// Each skip of SmokeParams::skips on and off, one thread, 3D 48³ plume after 30 steps:
// range(0) 0 α = β = 0 (no buoyancy, T unused) with the buoyancy and temperature skips on,
// 1 the same with them off; 2 no solids with the solid skip on, 3 off. The phase counters
// show where the time goes; the skipped work does not change the results.
void BM_Skips3D(benchmark::State& state) {
  ThreadScope threads(1);
  const int mode = static_cast<int>(state.range(0));
  SmokeParams p;
  if (mode <= 1) p.alpha = p.beta = 0.0;
  if (mode == 1) p.skips.buoyancy = p.skips.temperature = false;
  if (mode == 3) p.skips.solids = false;
  SmokeSolver<3> s(seed_scene<3>(IVec<3>(48), 0.5, /*solids=*/mode <= 1), p);
  for (int k = 0; k < 30; ++k) s.step();
  const auto before = s.phase_seconds();
  std::int64_t steps = 0;
  for (auto _ : state) {
    s.step();
    ++steps;
  }
  const auto after = s.phase_seconds();
  for (int ph = 0; ph < kPhaseCount; ++ph)
    state.counters[std::string(phase_name(ph)) + "_ms"] =
        1e3 * (after[static_cast<std::size_t>(ph)] - before[static_cast<std::size_t>(ph)]) / static_cast<double>(steps);
  const char* labels[] = {"alpha=beta=0, skips on", "alpha=beta=0, buoyancy+temperature skips off",
                          "no solids, skip on", "no solids, skip off"};
  state.SetLabel(labels[mode]);
}
BENCHMARK(BM_Skips3D)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

// One red–black Gauss–Seidel sweep of the fine pressure system (seed scene, n³ or n²): as
// two half sweeps (range(2) = 0, one pass over memory and one fork/join each) or in one pass
// (1, PoissonLevel::gauss_seidel_sweep: one fork/join and a barrier). Same bits either way.
template <int Dim>
void sweep_benchmark(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  ThreadScope threads(static_cast<int>(state.range(1)));
  const bool one_pass = state.range(2) == 1;
  const Scene<Dim> scene = seed_scene<Dim>(IVec<Dim>(n));
  SmokeSolver<Dim> sim(scene, SmokeParams{});  // only to build the solid mask
  const PoissonLevel<Dim> A = build_fine_level<Dim>(sim.grid().n, sim.grid().solid);
  std::vector<double> b = A.vector(), x = A.vector();
  for (std::ptrdiff_t c = 0; c < A.size; ++c)
    if (A.diag[c] > 0) b[c] = Rng(2, {static_cast<std::uint64_t>(c)}).uniform(-1.0, 1.0);
  for (auto _ : state) {
    if (one_pass) {
      A.gauss_seidel_sweep(b, x, 0, 1.0);
    } else {
      A.gauss_seidel_colour(b, x, 0, 1.0);
      A.gauss_seidel_colour(b, x, 1, 1.0);
    }
    benchmark::ClobberMemory();
  }
  state.counters["cells"] = static_cast<double>(A.unknowns);
}
void BM_GaussSeidelSweep2D(benchmark::State& s) { sweep_benchmark<2>(s); }
void BM_GaussSeidelSweep3D(benchmark::State& s) { sweep_benchmark<3>(s); }
BENCHMARK(BM_GaussSeidelSweep2D)->ArgsProduct({{256, 1024}, {1, 2}, {0, 1}})->ArgNames({"n", "threads", "one_pass"})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_GaussSeidelSweep3D)->ArgsProduct({{64, 128}, {1, 2}, {0, 1}})->ArgNames({"n", "threads", "one_pass"})->Unit(benchmark::kMicrosecond);

template <int Dim>
void poisson_benchmark(benchmark::State& state, const std::string& solver, int smoothing = 2) {
  ThreadScope threads(1);
  const int n = static_cast<int>(state.range(0));
  const Scene<Dim> scene = seed_scene<Dim>(IVec<Dim>(n));
  SmokeSolver<Dim> sim(scene, SmokeParams{});  // only to build the solid mask
  const PoissonLevel<Dim> A = build_fine_level<Dim>(sim.grid().n, sim.grid().solid);
  std::vector<double> b = A.vector();
  for (std::ptrdiff_t c = 0; c < A.size; ++c)
    if (A.diag[c] > 0) {
      Rng rng(1, {static_cast<std::uint64_t>(c)});
      b[c] = rng.uniform(-1.0, 1.0);
    }
  A.remove_null_space(b);
  PoissonParams pp;
  pp.solver = solver;
  pp.max_iterations = 20000;
  pp.smoothing = smoothing;
  auto s = make_poisson_solver<Dim>(pp);
  s->setup(A);
  std::vector<double> x = A.vector();
  PoissonStats st;
  for (auto _ : state) {
    std::fill(x.begin(), x.end(), 0.0);
    st = s->solve(A, b, x);
  }
  // Not "iterations": a counter of that name would overwrite the benchmark's own field in the JSON.
  state.counters["solver_iterations"] = st.iterations;
  state.counters["relative_residual"] = st.relative_residual;
}

void BM_Poisson2D_mgpcg(benchmark::State& s) { poisson_benchmark<2>(s, "mgpcg"); }
void BM_Poisson2D_mic_pcg(benchmark::State& s) { poisson_benchmark<2>(s, "mic_pcg"); }
void BM_Poisson2D_cg(benchmark::State& s) { poisson_benchmark<2>(s, "cg"); }
void BM_Poisson2D_sor(benchmark::State& s) { poisson_benchmark<2>(s, "sor"); }
void BM_Poisson3D_mgpcg(benchmark::State& s) { poisson_benchmark<3>(s, "mgpcg"); }
void BM_Poisson3D_mic_pcg(benchmark::State& s) { poisson_benchmark<3>(s, "mic_pcg"); }
// The multigrid smoothing sweeps (before and after the coarse correction) against time.
void BM_Poisson3D_mgpcg_smoothing(benchmark::State& s) {
  poisson_benchmark<3>(s, "mgpcg", static_cast<int>(s.range(1)));
}
BENCHMARK(BM_Poisson2D_mgpcg)->Arg(64)->Arg(128)->Arg(256)->Arg(512)->Arg(1024)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Poisson2D_mic_pcg)->Arg(64)->Arg(128)->Arg(256)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Poisson2D_cg)->Arg(64)->Arg(128)->Arg(256)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Poisson2D_sor)->Arg(64)->Arg(128)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Poisson3D_mgpcg)->Arg(32)->Arg(64)->Arg(128)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Poisson3D_mic_pcg)->Arg(32)->Arg(64)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Poisson3D_mgpcg_smoothing)->ArgsProduct({{64}, {1, 2, 3}})->ArgNames({"n", "sweeps"})->Unit(benchmark::kMillisecond);

}  // namespace
