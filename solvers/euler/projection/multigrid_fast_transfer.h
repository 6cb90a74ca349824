// The fast versions of the multigrid transfers (multigrid_transfer.h), the ones the V-cycle
// uses: rows of interior cells are handled separably, rows whose x axis is halved in passes
// with no per-cell dispatch, the residual is formed where it is restricted (never written),
// and restriction runs the planes of a colour in parallel. Same bits as reference:: for any
// thread count (tests/euler/multigrid_transfer_test.cpp).
#pragma once
#include <vector>

#include "euler/projection/multigrid_transfer.h"

namespace lumiflow::euler::fast {

// The operators of reference:: (multigrid_transfer.h), same arguments and bits.
template <int Dim>
void restrict_residual(const TransferLevels<Dim>& levels, const std::vector<double>& fine_b,
                       const std::vector<double>& fine_x, std::vector<double>& coarse_b);
template <int Dim>
void prolong_add(const TransferLevels<Dim>& levels, const std::vector<double>& coarse_x, std::vector<double>& fine_x);

}  // namespace lumiflow::euler::fast
