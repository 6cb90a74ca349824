// Poisson solvers for A p = b (poisson_system.h), selectable by name:
//
//   seed_jacobi  the seed report's Jacobi, eq. (13)-(14): p_new = (b + Σ p_valid)/n_valid from
//                p = 0, stops after max_iterations (default 50) or when max|p_new − p| < 1e-6
//                (the report's "maximum residual", an update size, not ‖b − Ap‖)
//   jacobi       damped Jacobi, ω = 2/3 unless `omega` is given; stops on ‖r‖/‖b‖ ≤ tolerance
//   rbgs         red–black Gauss–Seidel (ω = 1)
//   sor          red–black SOR, ω = 2/(1 + sin(π/N)), N the largest grid size, unless given
//   cg           unpreconditioned conjugate gradients
//   mic_pcg      CG preconditioned with modified incomplete Cholesky MIC(0) (Bridson 2015,
//                "Fluid Simulation for Computer Graphics" §5.3; τ = 0.97, σ = 0.25)
//   mgpcg        CG preconditioned with one geometric multigrid V-cycle (the default; red–black
//                Gauss–Seidel smoothing, cell-centred (bi/tri)linear prolongation, restriction
//                its transpose, coarse operators rediscretised from the fine links)
//
// Parameters (PoissonParams, defaults):
//   solver          "mgpcg"
//   tolerance       1e-6    stop when ‖b − Ap‖₂/‖b‖₂ ≤ tolerance (seed_jacobi: its own rule)
//   max_iterations  0       0 = the solver's default (seed_jacobi 50, jacobi/rbgs/sor 20000,
//                           cg/mic_pcg/mgpcg 2000); at most 1,000,000 (each is a sweep of the
//                           grid in every step)
//   omega           0       relaxation factor; 0 = the solver's default (see above)
//   smoothing       2       mgpcg: red–black GS sweeps before and after the coarse correction
//
// Every solver reports the iterations it did and the final relative residual ‖b − Ap‖/‖b‖,
// recomputed from p at the end (never a recurrence estimate).
#pragma once
#include <algorithm>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/param_reader.h"
#include "euler/projection/multigrid.h"
#include "euler/projection/poisson_system.h"

namespace lumiflow::euler {

struct PoissonParams {
  std::string solver = "mgpcg";
  double tolerance = 1e-6;
  int max_iterations = 0;
  double omega = 0.0;
  int smoothing = 2;

  void read(ParamReader& r);  // reads and checks these keys; the caller calls finish()
};

struct PoissonStats {
  int iterations = 0;
  double relative_residual = 0.0;  // ‖b − Ap‖₂ / ‖b‖₂ at exit (0 when b = 0)
  bool converged = false;
};

// Called after every iteration with (iteration, ‖r‖/‖b‖) when given (time-to-residual curves).
using PoissonMonitor = std::function<void(int, double)>;

template <int Dim>
class PoissonSolver {
 public:
  virtual ~PoissonSolver() = default;
  virtual std::string name() const = 0;
  // Prepares for a system (preconditioners, hierarchies); called again when A changes.
  virtual void setup(const PoissonLevel<Dim>& A) = 0;
  // Solves A x = b (padded vectors; x is the initial guess and the result).
  virtual PoissonStats solve(const PoissonLevel<Dim>& A, const std::vector<double>& b, std::vector<double>& x,
                             const PoissonMonitor& monitor = {}) = 0;
};

// The table of the solvers (poisson_solver.cpp): each row a name, a one-line description and
// the constructors for 2D and 3D. The parameter check, its list of choices and
// make_poisson_solver all read it; a new solver is a header and one row.
template <int Dim>
using PoissonSolverFactory = std::unique_ptr<PoissonSolver<Dim>> (*)(const PoissonParams&);

struct PoissonSolverEntry {
  std::string_view name;
  std::string_view description;
  PoissonSolverFactory<2> make_2d;
  PoissonSolverFactory<3> make_3d;
};

std::span<const PoissonSolverEntry> poisson_solver_table();
// The names of the table, in its order.
const std::vector<std::string>& poisson_solver_names();

template <int Dim>
std::unique_ptr<PoissonSolver<Dim>> make_poisson_solver(const PoissonParams& params);

// ‖b − Ax‖₂/‖b‖₂ (0 when b = 0).
template <int Dim>
double relative_residual(const PoissonLevel<Dim>& A, const std::vector<double>& b, const std::vector<double>& x) {
  std::vector<double> r = A.vector();
  A.residual(b, x, r);
  const double nb = norm2(b);
  return nb > 0 ? norm2(r) / nb : norm2(r);
}

// Bytes a solver holds for a system of n interior cells (for memory estimates before a run):
// the CG family's four work vectors (pcg.h), MIC(0)'s preconditioner and scratch, mgpcg's
// multigrid hierarchy, the Jacobi variants' second iterate, and the residual vector of the
// final check.
template <int Dim>
double poisson_solver_bytes(const std::string& solver, const IVec<Dim>& n) {
  const double padded = padded_cell_count<Dim>(n);
  double bytes = 8 * padded;
  if (solver == "cg" || solver == "mic_pcg" || solver == "mgpcg") bytes += 32 * padded;
  if (solver == "mic_pcg") bytes += 16 * padded;
  if (solver == "mgpcg") bytes += multigrid_bytes<Dim>(n);
  if (solver == "jacobi" || solver == "seed_jacobi") bytes += 8 * padded;
  return bytes;
}

// A zero right-hand side has the solution x = 0 (and ‖r‖/‖b‖ is undefined): the iterative
// solvers answer it without iterating. Returns true when `norm_b` is 0 and it did.
inline bool solved_zero_rhs(double norm_b, std::vector<double>& x, PoissonStats& s) {
  if (norm_b != 0) return false;
  std::fill(x.begin(), x.end(), 0.0);
  s.converged = true;
  return true;
}

}  // namespace lumiflow::euler
