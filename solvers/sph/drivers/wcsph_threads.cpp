// Solver "wcsph_threads": the seed's OpenMP attempt redone (report §三(五): "no visible
// speed-up"). Runs the same scene for `steps` steps with 1 thread and with `threads`
// threads, checks that both end with the same bits, and times every phase.
//
// Parameters: kThreadsDocs below, the scene and every WcsphParams key, as for wcsph_run
// (types, defaults and bounds: docs/parameters.md).
//
// Outputs: metrics particles, pairs (neighbour pairs at the end), identical_bits (1 when the
// positions and velocities of the two runs are equal bit for bit), kinetic_energy.
// Timings: t1_<phase>, tN_<phase> (seconds per step), t1_step, tN_step, speedup.
#include "core/dispatch_dim.h"
#include "core/parallel.h"
#include "core/stopwatch.h"
#include "sph/drivers/scene_params.h"
#include "sph/drivers/sph_solvers.h"
#include "sph/wcsph/wcsph.h"

namespace lumiflow::sph {
namespace {

constexpr ParamDoc kThreadsDocs[] = {
    {"steps", "", "timed steps of each run"},
    {"warmup", "", "steps before the timed ones (to leave the initial lattice)"},
    {"threads", "", "the parallel run's thread count"},
};

struct WcsphThreadsParams {
  WcsphParams sim;
  int steps = 200, warmup = 20, threads = 2;
  std::optional<harness::UsedScene> used_scene;  // the scene file as read, for the case's scene.json

  void read(ParamReader& r) {
    const SceneAndOverrides in(r);
    sim = in.params();
    used_scene = in.used_scene();
    const int max_steps = static_cast<int>(kMaxSteps);
    r.document(kThreadsDocs);
    r.get_in("steps", steps, 1, max_steps).get_in("warmup", warmup, 0, max_steps).get_in("threads", threads, 1, 256);
    // One solver at a time, and the end states of both runs (positions and velocities).
    estimate_solver_memory(in);
    const WcsphCounts n = count_particles(sim);
    in.keys().estimate_memory("spacing", 2 * 2 * sim.dim * 8.0 * n.fluid, "for the end states of the two runs");
    r.finish();
  }
};

template <int Dim>
void run_dim(const WcsphThreadsParams& p, harness::CaseContext& ctx) {
  struct Result {
    std::vector<Vec<Dim>> x, v;
    std::array<double, kPhaseCount> phase{};
    double step = 0, ke = 0;
    std::size_t pairs = 0;
  };
  auto run = [&](int threads) {
    ThreadScope scope(threads);
    Wcsph<Dim> s(p.sim, ctx.rng_seed);
    for (int k = 0; k < p.warmup; ++k) s.step();
    const auto before = s.phase_seconds();
    const Stopwatch watch;
    for (int k = 0; k < p.steps; ++k) {
      s.step();
      ctx.progress.steps(k + 1, p.steps);
    }
    Result r;
    r.step = watch.seconds() / p.steps;
    for (int ph = 0; ph < kPhaseCount; ++ph)
      r.phase[static_cast<std::size_t>(ph)] = (s.phase_seconds()[static_cast<std::size_t>(ph)] - before[static_cast<std::size_t>(ph)]) / p.steps;
    r.x = s.fluid().x;
    r.v = s.fluid().v;
    r.ke = s.kinetic_energy();
    r.pairs = s.neighbours().pairs();
    return r;
  };
  const Result one = run(1), many = run(p.threads);
  ctx.out.metric("particles", static_cast<double>(one.x.size()));
  ctx.out.metric("pairs", static_cast<double>(one.pairs));
  ctx.out.metric("identical_bits", one.x == many.x && one.v == many.v ? 1.0 : 0.0);
  ctx.out.metric("kinetic_energy", one.ke);
  for (int ph = 0; ph < kPhaseCount; ++ph) {
    const std::string name = kPhaseNames[static_cast<std::size_t>(ph)];
    ctx.out.timing("t1_" + name, one.phase[static_cast<std::size_t>(ph)]);
    ctx.out.timing("tN_" + name, many.phase[static_cast<std::size_t>(ph)]);
  }
  ctx.out.timing("t1_step", one.step);
  ctx.out.timing("tN_step", many.step);
  ctx.out.timing("speedup", one.step / many.step);
}

void run_threads(const WcsphThreadsParams& p, harness::CaseContext& ctx) {
  write_used_scene(p.used_scene, ctx.out);
  dispatch_dim(p.sim.dim, [&]<int Dim>() { run_dim<Dim>(p, ctx); });
}

}  // namespace

harness::SolverInfo wcsph_threads_solver() {
  return harness::make_solver<WcsphThreadsParams>("wcsph_threads", "sph", 1,
                                                  "WCSPH step time per phase, 1 vs N threads, with a bit-identity check",
                                                  run_threads);
}

}  // namespace lumiflow::sph
