// SPH speed: neighbour search (grid build + query, radius 2 × spacing, regular 3D block) for
// 27k and 104k particles, and WCSPH steps of the seed's 2D block (6,400), its 3D two blocks
// (27,648) and 3D dam breaks with wall particles (6,750 and 99,846), per phase, for 1 and 2
// threads; the seed 2D block also without viscosity (the ∇²W pass skipped); the 3D scenes
// also with the particles renumbered every 20 steps (reorder_every), by cells in Z-order or in
// the grid's order, and the 100k dam break also from a random particle order (what a long run
// without renumbering comes to).
// DFSPH and IISPH steps of the same 3D dam breaks (6,750 and 99,846 particles, cubic spline,
// CFL step of at most 5 ms, tolerance 0.01 %), 1 and 2 threads, with the pressure-solver
// iterations per step and the mean compression as counters; DFSPH also on the 6,750-particle
// scene sampled at 3 and 4 cm (the iterations against the column's depth in layers).
// Neighbour pairs and solver iterations are deterministic counters; phase times are seconds per step. Every step
// benchmark runs a fixed number of steps after 20 warm-up steps (the same work each time:
// for the seed scenes, the fall before the impact).
//   build/bin/lumiflow-bench-sph [--benchmark_filter=...]
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <algorithm>
#include <memory>

#include "core/blowup.h"
#include "core/parallel.h"
#include "core/rng.h"
#include "sph/fluid/pressure_solvers.h"
#include "sph/neighbors/uniform_grid.h"
#include "sph/wcsph/wcsph.h"

namespace {

using namespace lumiflow;
using namespace lumiflow::sph;

std::vector<Vec3> cube(int n, double s) {
  std::vector<Vec3> p;
  p.reserve(static_cast<std::size_t>(n) * n * n);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) p.push_back(Vec3((i + 0.5) * s, (j + 0.5) * s, (k + 0.5) * s));
  return p;
}

// Args: particles per axis, threads.
void BM_NeighborSearch(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  ThreadScope threads(static_cast<int>(state.range(1)));
  const double s = 0.01, r = 2 * s;
  const auto p = cube(n, s);
  UniformGrid<3> grid;
  NeighborList nl;
  for (auto _ : state) {
    grid.build(p.data(), p.size(), Vec3(0.0), Vec3(n * s), r);
    find_neighbors(grid, p.data(), p.size(), r, true, nl);
    benchmark::DoNotOptimize(nl.row(0).begin());
  }
  state.counters["particles"] = static_cast<double>(p.size());
  state.counters["pairs"] = static_cast<double>(nl.pairs());
  state.counters["ns_per_particle"] =
      benchmark::Counter(static_cast<double>(p.size()), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_NeighborSearch)->Args({30, 1})->Args({30, 2})->Args({47, 1})->Args({47, 2})->ArgNames({"n", "threads"})->Unit(benchmark::kMillisecond)->UseRealTime();

// experiments/scenes/sph/block2d_seed.json
WcsphParams seed2d() {
  WcsphParams p;
  p.jitter = 1.0;
  p.pressure_kernel = KernelKind::Poly6;
  p.kernel_constants = KernelConstants::Laplacian30;
  return p;
}

// experiments/scenes/sph/twoblocks3d_seed.json
WcsphParams seed3d() {
  WcsphParams p;
  p.kernel_constants = KernelConstants::Laplacian30;
  p.dim = 3;
  p.box_lo = {-0.02, -0.02, -0.02};
  p.box_hi = {1.22, 1.22, 1.22};
  p.blocks = {{{0.06, 0.06, 0.36}, {0.54, 0.54, 0.84}, {0.0, 0.0, -1.0}},
              {{0.54, 0.54, 0.36}, {1.02, 1.02, 0.84}, {0.0, 0.0, -1.0}}};
  p.jitter = 1.0;
  p.stiffness = 20.0;
  p.viscosity = 8e-5;
  p.gravity = {0.0, 0.0, -9.8};
  p.dt = 0.002;
  return p;
}

WcsphParams dambreak3d() {
  WcsphParams p;
  p.dim = 3;
  p.dam_a = 0.3;
  p.tank_length = 1.8;
  p.tank_height = 0.9;
  p.tank_depth = 0.3;
  p.gravity = {0.0, -9.81, 0.0};
  p.pressure_scale = PressureScale::SoundSpeed;
  p.sound_speed = 35.0;
  p.viscosity_form = ViscosityForm::Muller;
  p.viscosity = 20.0;
  p.mass_rule = MassRule::Lattice;
  p.walls = WallModel::Particles;
  p.time_step = TimeStepRule::Cfl;
  p.dt = 1e-3;
  return p;
}

// Arg of the step benchmarks: threads. `reorder_every`: the Z-order renumbering (0 = off);
// `scrambled`: the particles start in a random order (Fisher–Yates with a counter-seeded
// stream), the order a long run reaches when particles mix and are never renumbered.
template <int Dim>
void run_steps(benchmark::State& state, WcsphParams params, int reorder_every = 0, bool scrambled = false,
               ReorderOrder order = ReorderOrder::Morton) {
  ThreadScope threads(static_cast<int>(state.range(0)));
  params.reorder_every = reorder_every;
  params.reorder_order = order;
  std::unique_ptr<Wcsph<Dim>> sp;
  if (!scrambled) {
    sp = std::make_unique<Wcsph<Dim>>(params, 1);
  } else {
    std::vector<Vec<Dim>> x, v;
    {
      const Wcsph<Dim> s0(params, 1);
      x = s0.fluid().x;
      v = s0.fluid().v;
    }
    for (std::size_t i = x.size(); i > 1; --i) {
      Rng rng(5, {i});
      const std::size_t j = std::min(i - 1, static_cast<std::size_t>(rng.uniform() * static_cast<double>(i)));
      std::swap(x[i - 1], x[j]);
      std::swap(v[i - 1], v[j]);
    }
    sp = std::make_unique<Wcsph<Dim>>(params, std::move(x), std::move(v));
  }
  Wcsph<Dim>& s = *sp;
  for (int k = 0; k < 20; ++k) s.step();  // leave the initial lattice
  const auto before = s.phase_seconds();
  const std::int64_t steps0 = s.steps();
  const double t0 = s.time();
  try {
    for (auto _ : state) s.step();
  } catch (const BlowUpError& e) {
    state.SkipWithError(e.what());
    return;
  }
  const double steps = static_cast<double>(s.steps() - steps0);
  double total = 0;
  for (int ph = 0; ph < kPhaseCount; ++ph) {
    const double t = (s.phase_seconds()[ph] - before[ph]) / steps;
    state.counters[std::string("s_") + kPhaseNames[ph]] = t;
    total += t;
  }
  state.counters["particles"] = static_cast<double>(s.fluid().size());
  state.counters["pairs"] = static_cast<double>(s.neighbours().pairs());
  state.counters["us_per_particle_step"] = 1e6 * total / static_cast<double>(s.fluid().size());
  state.counters["dt_mean_ms"] = 1e3 * (s.time() - t0) / steps;
  state.counters["s_per_simulated_s"] = total * steps / (s.time() - t0);
  // Peak resident memory of the whole process so far, per particle (an upper bound).
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  state.counters["peak_rss_bytes_per_particle"] = 1024.0 * static_cast<double>(ru.ru_maxrss) / static_cast<double>(s.fluid().size());
}

void BM_WcsphStepSeed2D(benchmark::State& state) { run_steps<2>(state, seed2d()); }
// The same without viscosity: the ∇²W pass is skipped when μ = 0.
void BM_WcsphStepSeed2DNoViscosity(benchmark::State& state) {
  WcsphParams p = seed2d();
  p.viscosity = 0.0;
  run_steps<2>(state, p);
}
void BM_WcsphStepSeed3D(benchmark::State& state) { run_steps<3>(state, seed3d()); }
void BM_WcsphStepDamBreak3D(benchmark::State& state) { run_steps<3>(state, dambreak3d()); }
// ~100k particles: a = 0.8 m, depth 0.5 m, spacing 0.0185: 43 × 86 × 27 = 99,846 fluid particles.
WcsphParams dambreak3d_100k() {
  WcsphParams p = dambreak3d();
  p.spacing = 0.0185;
  p.h = 2 * p.spacing;
  p.dam_a = 0.8;
  p.tank_length = 4.8;
  p.tank_height = 1.8;
  p.tank_depth = 0.5;
  p.sound_speed = 55.0;
  return p;
}
void BM_WcsphStepDamBreak3D100k(benchmark::State& state) { run_steps<3>(state, dambreak3d_100k()); }
// Renumbering every 20 steps (reorder_every = 20; other bits than without), the cells in
// Z-order (ZOrder) or in the grid's x-fastest order (CellOrder).
constexpr ReorderOrder kCells = ReorderOrder::Cells;
void BM_WcsphStepSeed3DZOrder(benchmark::State& state) { run_steps<3>(state, seed3d(), 20); }
void BM_WcsphStepSeed3DCellOrder(benchmark::State& state) { run_steps<3>(state, seed3d(), 20, false, kCells); }
void BM_WcsphStepDamBreak3DZOrder(benchmark::State& state) { run_steps<3>(state, dambreak3d(), 20); }
void BM_WcsphStepDamBreak3DCellOrder(benchmark::State& state) { run_steps<3>(state, dambreak3d(), 20, false, kCells); }
void BM_WcsphStepDamBreak3D100kZOrder(benchmark::State& state) { run_steps<3>(state, dambreak3d_100k(), 20); }
void BM_WcsphStepDamBreak3D100kCellOrder(benchmark::State& state) {
  run_steps<3>(state, dambreak3d_100k(), 20, false, kCells);
}
// The 100k dam break from a random particle order, without and with the renumbering.
void BM_WcsphStepDamBreak3D100kScrambled(benchmark::State& state) { run_steps<3>(state, dambreak3d_100k(), 0, true); }
void BM_WcsphStepDamBreak3D100kScrambledZOrder(benchmark::State& state) {
  run_steps<3>(state, dambreak3d_100k(), 20, true);
}
void BM_WcsphStepDamBreak3D100kScrambledCellOrder(benchmark::State& state) {
  run_steps<3>(state, dambreak3d_100k(), 20, true, kCells);
}
BENCHMARK(BM_WcsphStepSeed2D)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(200);
BENCHMARK(BM_WcsphStepSeed2DNoViscosity)->Arg(1)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(200);
BENCHMARK(BM_WcsphStepSeed3D)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(200);
BENCHMARK(BM_WcsphStepDamBreak3D)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(200);
BENCHMARK(BM_WcsphStepDamBreak3D100k)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(30);
BENCHMARK(BM_WcsphStepSeed3DZOrder)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(200);
BENCHMARK(BM_WcsphStepSeed3DCellOrder)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(200);
BENCHMARK(BM_WcsphStepDamBreak3DZOrder)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(200);
BENCHMARK(BM_WcsphStepDamBreak3DCellOrder)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(200);
BENCHMARK(BM_WcsphStepDamBreak3D100kZOrder)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(30);
BENCHMARK(BM_WcsphStepDamBreak3D100kCellOrder)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(30);
BENCHMARK(BM_WcsphStepDamBreak3D100kScrambled)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(30);
BENCHMARK(BM_WcsphStepDamBreak3D100kScrambledZOrder)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(30);
BENCHMARK(BM_WcsphStepDamBreak3D100kScrambledCellOrder)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(30);

// The incompressible solvers on a dam break: the cubic spline for density and pressure (their
// gradient is the density kernel's), the longest step 5 ms. Arg: threads. Counters: the
// density and divergence iterations per timed step (deterministic), seconds per phase and per
// simulated second, µs per particle-step and per particle-step and iteration, and the mean
// compression mean_i max(ρ_i/ρ0 − 1, 0) after each timed step, in per cent (the density error
// the solves bound).
WcsphParams incompressible(WcsphParams p) {
  p.density_kernel = KernelKind::CubicSpline;
  p.pressure_kernel = KernelKind::CubicSpline;
  p.dt = 5e-3;
  return p;
}

// threads_override > 0 fixes the thread count; otherwise it is the benchmark's Arg.
// particle_mass > 0 replaces the scene's particle mass (before the first density pass).
void run_pressure_steps(benchmark::State& state, PressureSolver kind, const WcsphParams& params,
                        const PressureSolveParams& solve = {}, int threads_override = 0, double particle_mass = 0) {
  ThreadScope threads(threads_override > 0 ? threads_override : static_cast<int>(state.range(0)));
  const std::unique_ptr<SphSolver<3>> sp = make_pressure_solver<3>(kind, params, solve, 1);
  SphSolver<3>& s = *sp;
  if (particle_mass > 0) {
    s.fluid().mass = particle_mass;
    s.update_density();
  }
  for (int k = 0; k < 20; ++k) s.step();  // leave the initial lattice (and the first solves)
  const auto before = s.phase_times();
  const double t0 = s.time();
  const std::int64_t steps0 = s.steps();
  double density_it = 0, divergence_it = 0, compression = 0;
  try {
    for (auto _ : state) {
      s.step();
      density_it += s.last_solve().density_iterations;
      divergence_it += s.last_solve().divergence_iterations;
      state.PauseTiming();
      compression += s.mean_compression();
      state.ResumeTiming();
    }
  } catch (const BlowUpError& e) {
    state.SkipWithError(e.what());
    return;
  }
  const double steps = static_cast<double>(s.steps() - steps0);
  const auto after = s.phase_times();
  double total = 0;
  for (std::size_t ph = 0; ph < after.size(); ++ph) {
    const double t = (after[ph].second - before[ph].second) / steps;
    state.counters["s_" + after[ph].first] = t;
    total += t;
  }
  const double n = static_cast<double>(s.fluid().size());
  state.counters["particles"] = n;
  state.counters["density_iterations"] = density_it / steps;
  state.counters["divergence_iterations"] = divergence_it / steps;
  state.counters["dt_mean_ms"] = 1e3 * (s.time() - t0) / steps;
  state.counters["mean_compression_pct"] = 100.0 * compression / steps;
  state.counters["s_per_simulated_s"] = total * steps / (s.time() - t0);
  state.counters["us_per_particle_step"] = 1e6 * total / n;
  state.counters["us_per_particle_step_iteration"] =
      1e6 * total / n / std::max(1.0, (density_it + divergence_it) / steps);
}
void BM_DfsphStepDamBreak3D(benchmark::State& state) {
  run_pressure_steps(state, PressureSolver::Dfsph, incompressible(dambreak3d()));
}
// The full last-step stiffness as the warm start (warm_start_factor 1; the default is half).
void BM_DfsphStepDamBreak3DFullWarmStart(benchmark::State& state) {
  PressureSolveParams q;
  q.warm_start_factor = 1.0;
  run_pressure_steps(state, PressureSolver::Dfsph, incompressible(dambreak3d()), q);
}
// The constant-density solve over-relaxed (density_relaxation 1.3; the default is 1).
void BM_DfsphStepDamBreak3DRelaxed(benchmark::State& state) {
  PressureSolveParams q;
  q.density_relaxation = 1.3;
  run_pressure_steps(state, PressureSolver::Dfsph, incompressible(dambreak3d()), q);
}
// The particle mass of SPlisHSPlasH (FluidModel::initMasses: m = 0.8 ρ0 (2r)³ with the particle
// diameter 2r = spacing) in place of the lattice mass rule's ρ0 / Σ W: the sampled column starts
// at about 0.8 ρ0 and settles into a denser packing.
void BM_DfsphStepDamBreak3DReferenceMass(benchmark::State& state) {
  const WcsphParams p = incompressible(dambreak3d());
  run_pressure_steps(state, PressureSolver::Dfsph, p, {}, 0, 0.8 * p.rho0 * p.spacing * p.spacing * p.spacing);
}
// The same dam break sampled coarser (Arg: spacing in mm, h = 2 spacings; one thread): the
// column is 2a / spacing layers deep, and the iterations of the half warm start grow with it.
void BM_DfsphStepDamBreak3DSpacing(benchmark::State& state) {
  WcsphParams p = incompressible(dambreak3d());
  p.spacing = 1e-3 * static_cast<double>(state.range(0));
  p.h = 2 * p.spacing;
  run_pressure_steps(state, PressureSolver::Dfsph, p, {}, 1);
}
void BM_IisphStepDamBreak3D(benchmark::State& state) {
  run_pressure_steps(state, PressureSolver::Iisph, incompressible(dambreak3d()));
}
void BM_DfsphStepDamBreak3D100k(benchmark::State& state) {
  run_pressure_steps(state, PressureSolver::Dfsph, incompressible(dambreak3d_100k()));
}
void BM_IisphStepDamBreak3D100k(benchmark::State& state) {
  run_pressure_steps(state, PressureSolver::Iisph, incompressible(dambreak3d_100k()));
}
BENCHMARK(BM_DfsphStepDamBreak3D)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(100);
BENCHMARK(BM_DfsphStepDamBreak3DFullWarmStart)->Arg(1)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(100);
BENCHMARK(BM_DfsphStepDamBreak3DRelaxed)->Arg(1)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(100);
BENCHMARK(BM_DfsphStepDamBreak3DReferenceMass)->Arg(1)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(100);
BENCHMARK(BM_DfsphStepDamBreak3DSpacing)->Arg(30)->Arg(40)->ArgName("spacing_mm")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(100);
BENCHMARK(BM_IisphStepDamBreak3D)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(100);
BENCHMARK(BM_DfsphStepDamBreak3D100k)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(10);
BENCHMARK(BM_IisphStepDamBreak3D100k)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(10);

}  // namespace
