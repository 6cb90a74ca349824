// Solver "euler_poisson_scaling": time-to-residual of the Poisson solvers on the seed's scenes
// at several sizes. For each size the framework's scene (smoke/scene.h seed_scene) is run for
// `warmup_steps` steps with mgpcg; the divergence of the velocity before the next projection
// gives the right-hand side b (made compatible), and every solver solves A p = b from p = 0.
//
// Parameters: kScalingDocs below (types, defaults, bounds: docs/parameters.md).
//
// Outputs: series residual_<n>_<solver> (iteration, relative_residual): deterministic;
// metrics iterations_<n>_<solver>, residual_<n>_<solver>, and over all sizes
// max_iterations_<solver>, min_iterations_<solver>, max_residual_<solver>; timings
// solve_<n>_<solver>_seconds
// (a second solve without the per-iteration residual monitor) and setup seconds.
#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "core/dispatch_dim.h"
#include "core/stopwatch.h"
#include "euler/drivers/euler_solvers.h"
#include "euler/smoke/smoke_solver.h"

namespace lumiflow::euler {
namespace {

constexpr ParamDoc kScalingDocs[] = {
    {"dim", "", "2 or 3: which of the seed's scenes, and which size list"},
    {"sizes", "cells", "2D: cells per axis (n × n), one system per size"},
    {"sizes_3d", "cells", "3D: cells per axis (n × n × n)"},
    {"solvers", "", "the Poisson solvers to compare (names of the solver table, projection/poisson_solver.h)"},
    {"tolerance", "", "the relative residual ‖r‖/‖b‖ every solver iterates to"},
    {"max_iterations", "", "cap for every solver except jacobi_undamped (which stops at 50)"},
    {"warmup_steps", "", "smoke steps (with mgpcg) before the system is taken, so that b is a real divergence"},
};

struct ScalingParams {
  int dim = 2;
  std::vector<int> sizes = {64, 128, 256};
  std::vector<int> sizes_3d = {32, 64};
  std::vector<std::string> solvers = {"jacobi_undamped", "sor", "cg", "mic_pcg", "mgpcg"};
  double tolerance = 1e-6;
  int max_iterations = 5000;
  int warmup_steps = 20;

  void read(ParamReader& r) {
    r.document(kScalingDocs);
    r.get("dim", dim).get("sizes", sizes).get("sizes_3d", sizes_3d).get("solvers", solvers).get("tolerance", tolerance);
    r.get_in("max_iterations", max_iterations, 1, 1000000).get_in("warmup_steps", warmup_steps, 1, 100000);
    r.check("dim", dim == 2 || dim == 3, "2 or 3");
    // Each size and solver names metrics and series: an empty list would measure nothing, a
    // repeated entry would write the same names twice.
    const std::vector<int>& used = dim == 2 ? sizes : sizes_3d;
    r.check(dim == 2 ? "sizes" : "sizes_3d", !used.empty() && distinct(used), "a non-empty list of distinct sizes");
    for (int n : sizes) r.check("sizes", n >= 8 && n <= 1024, "sizes from 8 to 1024");
    for (int n : sizes_3d) r.check("sizes_3d", n >= 8 && n <= 256, "sizes from 8 to 256");
    const auto& names = poisson_solver_names();
    r.check("solvers", !solvers.empty() && distinct(solvers), "a non-empty list of distinct solver names");
    for (const auto& s : solvers)
      r.check("solvers", std::find(names.begin(), names.end(), s) != names.end(), "known Poisson solver names");
    r.check("tolerance", tolerance > 0 && tolerance < 1, "a relative residual in (0, 1)");
    r.finish();
    dispatch_dim(dim, [&]<int Dim>() {
      const std::vector<int>& sizes_of_dim = Dim == 2 ? sizes : sizes_3d;
      estimate_memory<Dim>(r, *std::max_element(sizes_of_dim.begin(), sizes_of_dim.end()), Dim == 2 ? "sizes" : "sizes_3d");
    });
  }

  template <class T>
  static bool distinct(std::vector<T> v) {
    std::sort(v.begin(), v.end());
    return std::adjacent_find(v.begin(), v.end()) == v.end();
  }

  // The sizes run one after the other: the largest holds the plume solver, a second system,
  // b and x, and the largest solver's storage; every residual series is kept (one row per
  // iteration at most, each a std::vector of two doubles).
  template <int Dim>
  void estimate_memory(const ParamReader& r, int n, const std::string& key) const {
    const IVec<Dim> cells(n);
    double solver_bytes = 0;
    for (const auto& s : solvers) solver_bytes = std::max(solver_bytes, poisson_solver_bytes<Dim>(s, cells));
    const double bytes = SmokeSolver<Dim>::estimated_bytes(seed_scene<Dim>(cells), SmokeParams{}) +
                         poisson_level_bytes<Dim>(cells) + 16 * padded_cell_count<Dim>(cells) + solver_bytes;
    r.estimate_memory(key, bytes, "for the " + std::to_string(n) + "^" + std::to_string(Dim) + " systems and solvers");
    const double series = static_cast<double>((dim == 2 ? sizes : sizes_3d).size() * solvers.size()) *
                          (max_iterations + 2.0) * (40 + 2 * 8);
    r.estimate_memory("max_iterations", series, "for the residual series");
  }
};

struct Summary {
  std::map<std::string, double> max_it, min_it, max_res;
};

template <int Dim>
void run_size(const ScalingParams& p, int n, harness::CaseContext& ctx, Summary& sum) {
  const Scene<Dim> scene = seed_scene<Dim>(IVec<Dim>(n));
  SmokeSolver<Dim> sim(scene, SmokeParams{});
  for (int s = 0; s < p.warmup_steps; ++s) sim.step();
  sim.apply_sources();
  sim.advect_velocity();
  sim.add_buoyancy();
  sim.enforce_walls();
  const MacGrid<Dim>& g = sim.grid();
  const PoissonLevel<Dim> A = build_fine_level<Dim>(g.n, g.solid);
  std::vector<double> b = A.vector();
  const double scale = -1.3 * g.h * g.h / 0.01;
  for (std::ptrdiff_t id = 0; id < g.cell_count(); ++id) {
    const IVec<Dim> c = g.density.coord(id);
    const std::ptrdiff_t pc = A.padded(c);
    if (A.diag[pc] > 0) b[pc] = scale * g.divergence(c);
  }
  A.remove_null_space(b);
  for (const std::string& name : p.solvers) {
    PoissonParams pp;
    pp.solver = name;
    pp.tolerance = p.tolerance;
    pp.max_iterations = name == "jacobi_undamped" ? 0 : p.max_iterations;
    const std::string key = std::to_string(n) + "_" + name;
    Series series({"iteration", "relative_residual"});
    series.add_row({0.0, 1.0});
    {
      auto solver = make_poisson_solver<Dim>(pp);
      solver->setup(A);
      std::vector<double> x = A.vector();
      const PoissonStats st = solver->solve(A, b, x, [&](int it, double rel) { series.add_row({double(it), rel}); });
      ctx.out.metric("iterations_" + key, st.iterations);
      ctx.out.metric("residual_" + key, st.relative_residual);
      const double it = st.iterations;
      sum.max_it[name] = sum.max_it.count(name) ? std::max(sum.max_it[name], it) : it;
      sum.min_it[name] = sum.min_it.count(name) ? std::min(sum.min_it[name], it) : it;
      sum.max_res[name] = sum.max_res.count(name) ? std::max(sum.max_res[name], st.relative_residual) : st.relative_residual;
    }
    ctx.out.series("residual_" + key, std::move(series));
    Stopwatch phase;
    auto solver = make_poisson_solver<Dim>(pp);
    solver->setup(A);
    const double setup_seconds = phase.seconds();
    phase.restart();
    std::vector<double> x = A.vector();
    solver->solve(A, b, x);
    const double solve_seconds = phase.seconds();
    ctx.out.timing("setup_" + key + "_seconds", setup_seconds);
    ctx.out.timing("solve_" + key + "_seconds", solve_seconds);
  }
}

void run_scaling(const ScalingParams& p, harness::CaseContext& ctx) {
  int done = 0;
  Summary sum;
  const std::vector<int>& sizes = p.dim == 2 ? p.sizes : p.sizes_3d;
  for (int n : sizes) {
    dispatch_dim(p.dim, [&]<int Dim>() { run_size<Dim>(p, n, ctx, sum); });
    ctx.progress.steps(++done, static_cast<std::int64_t>(sizes.size()));
  }
  for (const auto& [name, v] : sum.max_it) ctx.out.metric("max_iterations_" + name, v);
  for (const auto& [name, v] : sum.min_it) ctx.out.metric("min_iterations_" + name, v);
  for (const auto& [name, v] : sum.max_res) ctx.out.metric("max_residual_" + name, v);
}

}  // namespace

harness::SolverInfo poisson_scaling_solver_info() {
  return harness::make_solver<ScalingParams>(
      "euler_poisson_scaling", "euler", 3,
      "Time-to-residual of the pressure Poisson solvers on the seed's smoke scenes at several grid sizes", run_scaling);
}

}  // namespace lumiflow::euler
