// Poisson solvers for A p = b (poisson_system.h), selectable by name:
//
//   jacobi_undamped  the seed report's Jacobi, eq. (13)-(14), undamped: p_new = (b + Σ p_valid)/n_valid from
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
// Parameters: kPoissonDocs below (types, defaults and bounds: docs/parameters.md).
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

inline constexpr ParamDoc kPoissonDocs[] = {
    {"solver", "", "the Poisson solver (the table of projection/poisson_solver.h; jacobi_undamped is the report's)"},
    {"tolerance", "", "stop when ‖b − Ap‖₂/‖b‖₂ ≤ tolerance (jacobi_undamped: the report's own rule)"},
    {"max_iterations", "", "0: the solver's default (jacobi_undamped 50, jacobi/rbgs/sor 20000, cg/mic_pcg/mgpcg 2000)"},
    {"omega", "", "relaxation factor; 0: the solver's default (jacobi 2/3, sor 2/(1 + sin(π/N)))"},
    {"smoothing", "", "mgpcg: red–black Gauss–Seidel sweeps before and after the coarse correction"},
};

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

// The table of the solvers (poisson_solver.cpp): each row a name, a one-line description, the
// constructors for 2D and 3D and what the solver holds beside the system. The parameter
// check, its list of choices, make_poisson_solver and the memory estimate all read it; a new
// solver is a header and one row.
template <int Dim>
using PoissonSolverFactory = std::unique_ptr<PoissonSolver<Dim>> (*)(const PoissonParams&);

struct PoissonSolverEntry {
  std::string_view name;
  std::string_view description;
  PoissonSolverFactory<2> make_2d;
  PoissonSolverFactory<3> make_3d;
  int work_vectors = 0;    // padded-grid vectors besides x, b and the final residual
  bool multigrid = false;  // holds a multigrid hierarchy (multigrid_bytes)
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
// the residual vector of the final check and the work vectors and hierarchy of its table row
// (an unknown name: none).
template <int Dim>
double poisson_solver_bytes(const std::string& solver, const IVec<Dim>& n);

// A zero right-hand side has the solution x = 0 (and ‖r‖/‖b‖ is undefined): the iterative
// solvers answer it without iterating. Returns true when `norm_b` is 0 and it did.
inline bool solved_zero_rhs(double norm_b, std::vector<double>& x, PoissonStats& s) {
  if (norm_b != 0) return false;
  std::fill(x.begin(), x.end(), 0.0);
  s.converged = true;
  return true;
}

}  // namespace lumiflow::euler
