// The table of Poisson solvers: one row per solver, from which the `solver` parameter's check,
// the list of choices in its error message and the construction all come.
#include "euler/projection/poisson_solver.h"

#include <algorithm>
#include <array>

#include "euler/projection/cg.h"
#include "euler/projection/jacobi.h"
#include "euler/projection/mgpcg.h"
#include "euler/projection/mic_pcg.h"
#include "euler/projection/jacobi_undamped.h"
#include "euler/projection/sor.h"

namespace lumiflow::euler {
namespace {

template <template <int> class Solver, int Dim>
std::unique_ptr<PoissonSolver<Dim>> construct(const PoissonParams& p) {
  return std::make_unique<Solver<Dim>>(p);
}

// A row of the table; instantiates the solver for both dimensions.
template <template <int> class Solver>
constexpr PoissonSolverEntry entry(std::string_view name, std::string_view description, int work_vectors,
                                   bool multigrid = false) {
  return {name, description, &construct<Solver, 2>, &construct<Solver, 3>, work_vectors, multigrid};
}

constexpr std::array kPoissonSolvers = {
    // Work vectors: the Jacobi variants' second iterate; the CG family's four (pcg.h), MIC(0)'s
    // preconditioner and scratch two more.
    entry<detail::JacobiUndamped>("jacobi_undamped",
                                  "the seed report's Jacobi, eq. (13)-(14): undamped, stops on the update size", 1),
    entry<detail::DampedJacobi>("jacobi", "damped Jacobi, omega = 2/3 unless given", 1),
    entry<detail::RedBlackGaussSeidel>("rbgs", "red-black Gauss-Seidel (omega = 1)", 0),
    entry<detail::SuccessiveOverRelaxation>("sor", "red-black SOR, omega = 2/(1 + sin(pi/N)) unless given", 0),
    entry<detail::PlainCg>("cg", "unpreconditioned conjugate gradients", 4),
    entry<detail::MicPcg>("mic_pcg", "CG preconditioned with MIC(0) (Bridson 2015, section 5.3)", 6),
    entry<detail::MgPcg>("mgpcg", "CG preconditioned with one geometric multigrid V-cycle (the default)", 4, true),
};

const PoissonSolverEntry* find_entry(std::string_view name) {
  for (const PoissonSolverEntry& e : kPoissonSolvers)
    if (e.name == name) return &e;
  return nullptr;
}

}  // namespace

std::span<const PoissonSolverEntry> poisson_solver_table() { return kPoissonSolvers; }

const std::vector<std::string>& poisson_solver_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const PoissonSolverEntry& e : kPoissonSolvers) v.emplace_back(e.name);
    return v;
  }();
  return names;
}

void PoissonParams::read(ParamReader& r) {
  r.document(kPoissonDocs);
  r.get("solver", solver).get("tolerance", tolerance).get_in("max_iterations", max_iterations, 0, 1000000);
  r.get("omega", omega);
  r.get("smoothing", smoothing);
  std::string list;
  for (const PoissonSolverEntry& e : kPoissonSolvers) list += (list.empty() ? "\"" : ", \"") + std::string(e.name) + "\"";
  r.check("solver", find_entry(solver) != nullptr, "one of " + list);
  r.check("tolerance", tolerance > 0 && tolerance < 1, "a relative residual in (0, 1)");
  r.check("omega", omega >= 0 && omega < 2, "a relaxation factor in (0, 2), or 0 for the default");
  r.check("smoothing", smoothing >= 1 && smoothing <= 8, "1 to 8 sweeps");
}

template <int Dim>
std::unique_ptr<PoissonSolver<Dim>> make_poisson_solver(const PoissonParams& p) {
  const PoissonSolverEntry* e = find_entry(p.solver);
  if (!e) throw ParamError("/solver", "unknown Poisson solver \"" + p.solver + "\"");
  if constexpr (Dim == 2) return e->make_2d(p);
  else return e->make_3d(p);
}

template std::unique_ptr<PoissonSolver<2>> make_poisson_solver<2>(const PoissonParams&);
template std::unique_ptr<PoissonSolver<3>> make_poisson_solver<3>(const PoissonParams&);

template <int Dim>
double poisson_solver_bytes(const std::string& solver, const IVec<Dim>& n) {
  const double padded = padded_cell_count<Dim>(n);
  double bytes = 8 * padded;
  if (const PoissonSolverEntry* e = find_entry(solver)) {
    bytes += 8.0 * e->work_vectors * padded;
    if (e->multigrid) bytes += multigrid_bytes<Dim>(n);
  }
  return bytes;
}

template double poisson_solver_bytes<2>(const std::string&, const IVec<2>&);
template double poisson_solver_bytes<3>(const std::string&, const IVec<3>&);

}  // namespace lumiflow::euler
