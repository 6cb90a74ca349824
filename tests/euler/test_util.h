// Helpers shared by the euler test suites.
#pragma once
#include <cmath>
#include <vector>

#include "core/rng.h"
#include "euler/grid/mac_grid.h"
#include "euler/projection/poisson_system.h"

namespace lumiflow::euler::test {

// The framework's plate, scaled: row ny/2, cells nx/4 .. 3nx/4-1 (docs/seed.md#fluid-mac-grid).
inline void add_plate(MacGrid<2>& g) {
  const int j = g.n[1] / 2;
  for (int i = g.n[0] / 4; i < 3 * g.n[0] / 4; ++i) g.solid[static_cast<std::size_t>(g.cell_index({i, j}))] = 1;
}
// The framework's 3D cube, dim/2 ± 2 on every axis (scaled for small grids).
inline void add_cube(MacGrid<3>& g) {
  for (int k = g.n[2] / 2 - 2; k <= g.n[2] / 2 + 2; ++k)
    for (int j = g.n[1] / 2 - 2; j <= g.n[1] / 2 + 2; ++j)
      for (int i = g.n[0] / 2 - 2; i <= g.n[0] / 2 + 2; ++i)
        if (g.inside({i, j, k})) g.solid[static_cast<std::size_t>(g.cell_index({i, j, k}))] = 1;
}

// Random face velocities in [-1, 1] on interior fluid faces, 0 on boundary faces.
template <int Dim>
void random_velocity(MacGrid<Dim>& g, std::uint64_t seed) {
  for (int a = 0; a < Dim; ++a) {
    Field<Dim>& u = g.vel[a];
    for (std::ptrdiff_t id = 0; id < u.count(); ++id) {
      Rng rng(seed, {static_cast<std::uint64_t>(a), static_cast<std::uint64_t>(id)});
      const double v = rng.uniform(-1.0, 1.0);
      u.data[static_cast<std::size_t>(id)] = g.boundary_face(a, u.coord(id)) ? 0.0 : v;
    }
  }
}

// A random right-hand side in the range of A (mean removed per region).
template <int Dim>
std::vector<double> random_rhs(const PoissonLevel<Dim>& A, std::uint64_t seed) {
  std::vector<double> b = A.vector();
  for (std::ptrdiff_t c = 0; c < A.size; ++c)
    if (A.diag[c] > 0) {
      Rng rng(seed, {static_cast<std::uint64_t>(c)});
      b[c] = rng.uniform(-1.0, 1.0);
    }
  A.remove_null_space(b);
  return b;
}

template <int Dim>
double max_face_difference(const MacGrid<Dim>& a, const MacGrid<Dim>& b) {
  double m = 0.0;
  for (int d = 0; d < Dim; ++d)
    for (std::size_t i = 0; i < a.vel[d].data.size(); ++i)
      m = std::max(m, std::abs(a.vel[d].data[i] - b.vel[d].data[i]));
  return m;
}

}  // namespace lumiflow::euler::test
