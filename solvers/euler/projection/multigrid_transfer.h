// The grid transfers of the multigrid hierarchy (multigrid.h) between a fine level and the
// next coarser one: the tables that define them, and the plain reference versions of the
// operators, one cell at a time, as the definition that multigrid_fast_transfer.h must match
// bit for bit (tests/euler/multigrid_transfer_test.cpp).
//
//  - Prolongation P: cell-centred (bi/tri)linear, per axis ¾ of the own coarse cell and ¼ of
//    the next one towards the fine cell, or all of the own one where the fine cell has no
//    link that way (wall, solid).
//  - Restriction R = Pᵀ, applied to the residual r = b − A x.
//
// The order of the floating-point sums is part of the definition (it fixes the bits): per
// fine row, the cells whose ¼ neighbours are all linked ("interior") are summed along x into
// a row buffer first, which then goes into the 2^(Dim−1) coarse rows with their full weights;
// the other cells scatter their 2^Dim weighted values directly. Restriction visits the coarse
// planes (last axis) in three colours, K ≡ 0, 1, 2 (mod 3), so that planes of one colour can
// run in parallel (their fine planes write to coarse planes K−1..K+1 only).
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "euler/projection/poisson_system.h"

namespace lumiflow::euler {

template <int Dim>
struct MultigridTransfer {
  // Per axis and fine index: its own coarse cell and the ¼-weight neighbour (= own if none).
  std::array<std::vector<int>, Dim> own, other;
  // Fine padded cell: bit a set if the ¼ neighbour on axis a exists and is linked.
  std::vector<std::uint8_t> allowed;
  // Fine padded cell: 1 if it has an equation and all its ¼ neighbours are used.
  std::vector<std::uint8_t> interior;
  bool x_halved = false;                      // axis 0 coarsened (ratio 2)
  int planes = 0;                             // coarse cells along the last axis
  std::vector<std::vector<int>> fine_planes;  // per coarse plane (last axis) its fine planes
};

// Padded coarse cells per row that the row buffers hold; a wider row has no row buffer and all
// its cells scatter directly (this is part of the definition of the bits too).
inline constexpr int kMaxCoarseRow = 1040;

// The tables of the transfer from `fine` to the level of nc cells (ratio per axis 1 or 2).
template <int Dim>
MultigridTransfer<Dim> make_multigrid_transfer(const PoissonLevel<Dim>& fine, const IVec<Dim>& ratio, const IVec<Dim>& nc);

// What a transfer operator works on: a fine level, the next coarser one and their tables.
template <int Dim>
struct TransferLevels {
  const PoissonLevel<Dim>& fine;
  const PoissonLevel<Dim>& coarse;
  const MultigridTransfer<Dim>& transfer;
};

// The reference operators, cell by cell and on one thread.
namespace reference {
// coarse_b = R (fine_b − A fine_x); coarse cells without an equation get 0.
template <int Dim>
void restrict_residual(const TransferLevels<Dim>& levels, const std::vector<double>& fine_b,
                       const std::vector<double>& fine_x, std::vector<double>& coarse_b);
// fine_x += P coarse_x on the fine cells with an equation.
template <int Dim>
void prolong_add(const TransferLevels<Dim>& levels, const std::vector<double>& coarse_x, std::vector<double>& fine_x);
}  // namespace reference

}  // namespace lumiflow::euler
