// The multigrid V-cycle (multigrid.h): the hierarchy, then per level pre-smoothing,
// restriction of the residual, the coarse correction, its prolongation and post-smoothing.
// The grid transfers are in multigrid_transfer.h (definition) and multigrid_fast_transfer.h
// (the versions used here).
#include "euler/projection/multigrid.h"

#include <algorithm>
#include <utility>

#include "euler/projection/multigrid_fast_transfer.h"

namespace lumiflow::euler {
namespace {

// The coarse operator, rediscretised from the fine links: a coarse link is the sum of the
// fine links that cross its coarse face, divided by the ratio r_a of that axis.
template <int Dim>
PoissonLevel<Dim> rediscretised_coarse_level(const PoissonLevel<Dim>& f, const IVec<Dim>& ratio, const IVec<Dim>& nc) {
  PoissonLevel<Dim> c;
  c.allocate(nc);
  Field<Dim> fshape(f.n, RVec<Dim>(0.5));
  fshape.data.clear();
  for (std::ptrdiff_t id = 0; id < volume<Dim>(f.n); ++id) {
    const IVec<Dim> fc = fshape.coord(id);
    const std::ptrdiff_t fp = f.padded(fc);
    IVec<Dim> cc;
    for (int a = 0; a < Dim; ++a) cc[a] = fc[a] / ratio[a];
    const std::ptrdiff_t cpid = c.padded(cc);
    for (int a = 0; a < Dim; ++a) {
      const double w = f.cp[a][fp];
      if (w <= 0 || fc[a] + 1 >= f.n[a]) continue;
      if ((fc[a] + 1) / ratio[a] != cc[a]) c.cp[a][cpid] += w / ratio[a];
    }
  }
  c.finalize();
  return c;
}

}  // namespace

template <int Dim>
void Multigrid<Dim>::build(const PoissonLevel<Dim>& fine, int smoothing) {
  fine_ = &fine;
  smoothing_ = smoothing;
  coarse_.clear();
  transfer_.clear();
  const PoissonLevel<Dim>* f = &fine;
  while (true) {
    // Coarsening: an axis of ≥ 4 cells is halved (n_c = ⌈n/2⌉), until none can be.
    IVec<Dim> ratio, nc;
    bool any = false;
    for (int a = 0; a < Dim; ++a) {
      ratio[a] = f->n[a] >= 4 ? 2 : 1;
      nc[a] = ratio[a] == 2 ? (f->n[a] + 1) / 2 : f->n[a];
      any = any || ratio[a] == 2;
    }
    if (!any) break;
    // Both from *f before coarse_ grows (f points into coarse_ from the second level on).
    transfer_.push_back(make_multigrid_transfer(*f, ratio, nc));
    PoissonLevel<Dim> coarse = rediscretised_coarse_level(*f, ratio, nc);
    coarse_.push_back(std::move(coarse));
    f = &coarse_.back();
  }
  const int L = levels();
  b_.assign(static_cast<std::size_t>(L), {});
  x_.assign(static_cast<std::size_t>(L), {});
  for (int l = 1; l < L; ++l) {
    b_[static_cast<std::size_t>(l)] = level(l).vector();
    x_[static_cast<std::size_t>(l)] = level(l).vector();
  }
}

template <int Dim>
void Multigrid<Dim>::smooth(int l, const std::vector<double>& b, std::vector<double>& x, bool forward,
                            int sweeps) const {
  const PoissonLevel<Dim>& A = level(l);
  for (int s = 0; s < sweeps; ++s) A.gauss_seidel_sweep(b, x, forward ? 0 : 1, 1.0);
}

template <int Dim>
void Multigrid<Dim>::cycle(int l, const std::vector<double>& b, std::vector<double>& x) {
  const PoissonLevel<Dim>& A = level(l);
  if (l == levels() - 1) {
    // Coarsest level: symmetric red–black Gauss–Seidel from x = 0.
    std::fill(x.begin(), x.end(), 0.0);
    smooth(l, b, x, true, 20);
    smooth(l, b, x, false, 20);
    return;
  }
  std::vector<double>& coarse_b = b_[static_cast<std::size_t>(l + 1)];
  std::vector<double>& coarse_x = x_[static_cast<std::size_t>(l + 1)];
  const TransferLevels<Dim> down{A, level(l + 1), transfer_[static_cast<std::size_t>(l)]};
  // 1. Pre-smoothing (red→black) from x = 0 (the first red half sweep needs no zeroed x, see
  //    gauss_seidel_red_from_zero): identical to zeroing x and sweeping.
  A.gauss_seidel_sweep_from_zero(b, x);
  smooth(l, b, x, true, smoothing_ - 1);
  // 2. Restriction of the residual: b_c = R (b − A x).
  fast::restrict_residual(down, b, x, coarse_b);
  // 3. Coarse correction: the V-cycle one level down.
  cycle(l + 1, coarse_b, coarse_x);
  // 4. Prolongation of the correction: x += P x_c.
  fast::prolong_add(down, coarse_x, x);
  // 5. Post-smoothing (black→red), so that the cycle is symmetric.
  smooth(l, b, x, false, smoothing_);
}

template <int Dim>
void Multigrid<Dim>::vcycle(const std::vector<double>& r, std::vector<double>& z) {
  cycle(0, r, z);
}

template class Multigrid<2>;
template class Multigrid<3>;

}  // namespace lumiflow::euler
