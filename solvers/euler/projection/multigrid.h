// Geometric multigrid hierarchy for the cell-centred pressure Poisson system, used as the
// preconditioner of mgpcg (in the spirit of McAdams, Sifakis, Teran 2010, "A parallel
// multigrid Poisson solver for fluids simulation on large grids").
//
//  - Coarsening: an axis with ≥ 4 cells is halved (n_c = ⌈n/2⌉), others are kept, until no
//    axis can be halved.
//  - Coarse operator: rediscretised from the fine links. A coarse link across a coarse face
//    normal to axis a is (Σ fine links crossing that face)/r_a, r_a ∈ {1, 2} the ratio on
//    axis a; this is −H²∇² scaled to match the restriction below, and it follows solids
//    (partially blocked coarse faces get partial weights).
//  - Prolongation P (multigrid_transfer.h): cell-centred (bi/tri)linear, 1D weights ¾ (own
//    coarse cell) and ¼ (the next one towards the fine cell). All weight goes to the own cell when the fine cell has
//    no link in that direction (domain wall or solid: interpolating across a thin plate would
//    couple pressures the plate separates; without this the iteration count grows with the
//    grid on the seed's plate scene). Rows of fine cells and columns of coarse cells without
//    equation are zero.
//  - Restriction R = Pᵀ, so that with a symmetric smoother (red→black before, black→red
//    after) and a symmetric coarsest solve the V-cycle is a symmetric preconditioner.
//  - Coarsest level: 20 symmetric red–black Gauss–Seidel sweeps.
#pragma once
#include <cstdint>
#include <vector>

#include "euler/projection/multigrid_transfer.h"
#include "euler/projection/poisson_system.h"

namespace lumiflow::euler {

template <int Dim>
class Multigrid {
 public:
  void build(const PoissonLevel<Dim>& fine, int smoothing);
  // z = V-cycle applied to r (z is overwritten).
  void vcycle(const std::vector<double>& r, std::vector<double>& z);
  int levels() const { return static_cast<int>(coarse_.size()) + 1; }
  const PoissonLevel<Dim>& level(int l) const { return l == 0 ? *fine_ : coarse_[static_cast<std::size_t>(l - 1)]; }

  // The transfer between level l (fine) and l + 1.
  using Transfer = MultigridTransfer<Dim>;
  const Transfer& transfer(int l) const { return transfer_[static_cast<std::size_t>(l)]; }

 private:
  void smooth(int l, const std::vector<double>& b, std::vector<double>& x, bool forward, int sweeps) const;
  void cycle(int l, const std::vector<double>& b, std::vector<double>& x);

  const PoissonLevel<Dim>* fine_ = nullptr;
  std::vector<PoissonLevel<Dim>> coarse_;
  std::vector<Transfer> transfer_;
  std::vector<std::vector<double>> b_, x_;  // per level work vectors (index 0 unused)
  int smoothing_ = 2;
};

// Bytes of the hierarchy Multigrid::build makes over a fine level of n cells (its coarsening
// rule: an axis of ≥ 4 cells is halved, n_c = ⌈n/2⌉): every coarse level with its b and x
// vectors, and per finer level the transfer's masks (allowed, interior) and index tables.
template <int Dim>
double multigrid_bytes(IVec<Dim> n) {
  double bytes = 0;
  while (true) {
    IVec<Dim> nc = n;
    bool any = false;
    double indices = 0;
    for (int a = 0; a < Dim; ++a) {
      if (n[a] >= 4) {
        nc[a] = (n[a] + 1) / 2;
        any = true;
      }
      indices += 2.0 * 4 * n[a] + 4.0 * n[a];  // own, other; fine_planes (last axis at most)
    }
    if (!any) return bytes;
    bytes += 2.0 * padded_cell_count<Dim>(n) + indices + poisson_level_bytes<Dim>(nc) + 16.0 * padded_cell_count<Dim>(nc);
    n = nc;
  }
}

}  // namespace lumiflow::euler
