// Pressure projection (seed report §3.1 "投影", eq. (9)-(16)).
//
//   1. b_c = −(ρ Δx²/Δt) (∇·u)_c on fluid cells                          eq. (12)-(13)
//      (optionally made compatible: the mean of b over each connected fluid region is
//      removed, because an inflow into a closed box has no incompressible solution; the
//      removed part is the uniform compression the inflow forces, reported as `mean_divergence`)
//   2. A p = b, A = −Δx²∇²_h with solid neighbours dropped from the stencil   eq. (10), (14)
//      by the selected Poisson solver (poisson_solver.h)
//   3. u_a(c) −= Δt/(ρΔx) (p_c − p_{c−e_a}) on every face between two fluid cells  eq. (15)-(16)
//      (boundary faces — walls, solids, inflow — keep their prescribed values).
//
// Parameters (ProjectionParams, defaults): the PoissonParams keys (solver "mgpcg", tolerance
// 1e-6, ...) and
//   compatible_rhs  true   remove the per-region mean of b (false: the seed's raw b)
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "euler/grid/mac_grid.h"
#include "euler/projection/poisson_solver.h"

namespace lumiflow::euler {

struct ProjectionParams {
  PoissonParams poisson;
  bool compatible_rhs = true;
};

struct ProjectionStats {
  PoissonStats poisson;
  double max_divergence_before = 0.0;  // max |∇·u| over fluid cells before the projection
  double max_divergence_after = 0.0;   // ... and after it
  double mean_divergence = 0.0;        // removed compatible part (largest region mean, 1/time)
};

template <int Dim>
class Projection {
 public:
  explicit Projection(ProjectionParams params) : params_(std::move(params)) {}

  ProjectionStats project(MacGrid<Dim>& grid, double dt, double rho);
  // Builds the Poisson system for the grid's solid mask and the solver's setup (multigrid
  // hierarchy, preconditioner) unless they are built for it already. project() calls it; a
  // solver calls it once before its first step, so that step times hold no setup.
  void prepare(const MacGrid<Dim>& grid);

  // Bytes prepare() and project() hold for a grid of n cells, for the memory estimate before
  // a run: the system, the solver's storage, b and p, the mask and a row maximum per row,
  // and during the setup an index field and the flood fill's stack (8 bytes per cell each).
  static double estimated_bytes(const IVec<Dim>& n, const ProjectionParams& params) {
    double cells = 1, rows = 1;
    for (int a = 0; a < Dim; ++a) cells *= n[a];
    for (int a = 1; a < Dim; ++a) rows *= n[a];
    return poisson_level_bytes<Dim>(n) + poisson_solver_bytes<Dim>(params.poisson.solver, n) +
           16 * padded_cell_count<Dim>(n) + cells + 8 * rows + 16 * cells;
  }

  const PoissonLevel<Dim>& system() const { return A_; }
  // Pressure of the last solve at cell c (0 in solids).
  double pressure(const IVec<Dim>& c) const { return p_[static_cast<std::size_t>(A_.padded(c))]; }
  const std::string& solver_name() const { return params_.poisson.solver; }

 private:
  void rebuild(const MacGrid<Dim>& grid);

  ProjectionParams params_;
  std::unique_ptr<PoissonSolver<Dim>> solver_;
  PoissonLevel<Dim> A_;
  IVec<Dim> n_{};
  std::vector<std::uint8_t> mask_;
  std::vector<double> b_, p_;
  bool built_ = false;
};

extern template class Projection<2>;
extern template class Projection<3>;

}  // namespace lumiflow::euler
