#include "euler/projection/projection.h"

#include <algorithm>
#include <cmath>

namespace lumiflow::euler {

template <int Dim>
void Projection<Dim>::rebuild(const MacGrid<Dim>& grid) {
  A_ = build_fine_level<Dim>(grid.n, grid.solid);
  n_ = grid.n;
  mask_ = grid.solid;
  if (!solver_) solver_ = make_poisson_solver<Dim>(params_.poisson);
  solver_->setup(A_);
  b_ = A_.vector();
  p_ = A_.vector();
  built_ = true;
}

template <int Dim>
void Projection<Dim>::prepare(const MacGrid<Dim>& g) {
  if (!built_ || !(n_ == g.n) || mask_ != g.solid) rebuild(g);
}

template <int Dim>
ProjectionStats Projection<Dim>::project(MacGrid<Dim>& g, double dt, double rho) {
  prepare(g);
  ProjectionStats s;
  const PoissonLevel<Dim>& A = A_;
  // 1. right-hand side, eq. (12)-(13)
  const double scale = -rho * g.h * g.h / dt;
  std::vector<double> row_max(static_cast<std::size_t>(A.rows()), 0.0);
  A.for_rows([&](std::ptrdiff_t r, std::ptrdiff_t base) {
    const std::uint8_t* solid = g.solid.data() + r * g.n[0];
    double m = 0.0;
    g.for_row_divergence(g.row_start(r), [&](int i, double d) {
      if (solid[i]) return;
      const std::ptrdiff_t pc = base + i;
      m = std::max(m, std::abs(d));
      b_[pc] = A.diag[pc] > 0 ? scale * d : 0.0;  // an isolated fluid cell has no equation
    });
    row_max[static_cast<std::size_t>(r)] = m;
  });
  s.max_divergence_before = *std::max_element(row_max.begin(), row_max.end());
  if (params_.compatible_rhs) {
    // max |Δb / scale| = max |Δb| / |scale|: division by a positive number is monotone
    // (and exact in sign), so dividing once gives the same bits as dividing every cell.
    s.mean_divergence = A.remove_null_space(b_) / std::abs(scale);
  }
  // 2. solve A p = b from p = 0 (no warm start: every solver gets the same problem)
  fill_vector(p_, 0.0);
  s.poisson = solver_->solve(A, b_, p_);
  // 3. velocity update on faces between two fluid cells, eq. (15)-(16)
  const double k = dt / (rho * g.h);
  for (int a = 0; a < Dim; ++a) {
    Field<Dim>& u = g.vel[a];
    const std::ptrdiff_t st = A.stride[a];
    const std::vector<double>& link = A.cp[a];
    const int nx = u.size[0];
    maybe_parallel_for(u.count() / nx, u.count(), [&](std::ptrdiff_t r) {
      const IVec<Dim> f = u.coord(r * nx);  // face (0, j[, k]) of the row
      if (a > 0 && (f[a] == 0 || f[a] == g.n[a])) return;  // domain walls keep their values
      const int i0 = a == 0 ? 1 : 0, i1 = a == 0 ? nx - 1 : nx;
      // the cell on the high side of face i is p0 + i, the one on the low side p0 + i − st
      const double* hi = p_.data() + A.padded(f);
      const double* lo = hi - st;
      const double* w = link.data() + (A.padded(f) - st);
      double* ur = u.data.data() + r * nx;
      for (int i = i0; i < i1; ++i) {
        const double updated = ur[i] - k * (hi[i] - lo[i]);
        ur[i] = w[i] > 0 ? updated : ur[i];  // a boundary face keeps its value
      }
    });
  }
  s.max_divergence_after = g.max_abs_divergence();
  return s;
}

template class Projection<2>;
template class Projection<3>;

}  // namespace lumiflow::euler
