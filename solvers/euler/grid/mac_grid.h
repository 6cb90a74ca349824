// The dimension-generic MAC grid (seed report §3.1, docs/seed.md#fluid-mac-grid).
//
//   vel[a]      face velocities of axis a, at (c + ½ - ½e_a)·h: U on the left (x) faces, V on the
//               bottom (y) faces, W on the bottom-in-z faces (z is up in 3D, y is up in 2D)
//   density     cell-centred smoke density ρ_smoke
//   temperature cell-centred temperature T
//   solid       cell mask (1 = solid); everything outside the domain is solid (the walls)
//
// A face is a *boundary face* when it lies on the domain boundary or touches a solid cell:
// its velocity is prescribed (0 for walls and solids, the source velocity on a source face)
// and the projection never changes it (seed eq. (14): solid neighbours leave the stencil).
#pragma once
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "core/parallel.h"
#include "euler/grid/field.h"
#include "euler/grid/interpolation.h"
#include "euler/grid/loops.h"

namespace lumiflow::euler {

template <int Dim>
class MacGrid {
 public:
  MacGrid() = default;
  MacGrid(const IVec<Dim>& cells, double cell_size, double ambient_temperature = 0.0) : n(cells), h(cell_size) {
    for (int a = 0; a < Dim; ++a)
      if (cells[a] <= 0) throw std::invalid_argument("MacGrid: cell counts must be positive");
    if (!(cell_size > 0) || !std::isfinite(cell_size)) throw std::invalid_argument("MacGrid: cell size must be > 0");
    for (int a = 0; a < Dim; ++a) vel[a] = Field<Dim>(n + unit<Dim>(a), face_offset(a));
    density = Field<Dim>(n, RVec<Dim>(0.5));
    temperature = Field<Dim>(n, RVec<Dim>(0.5), ambient_temperature);
    solid.assign(static_cast<std::size_t>(volume<Dim>(n)), 0);
  }

  IVec<Dim> n{};
  double h = 1.0;
  std::array<Field<Dim>, Dim> vel;
  Field<Dim> density, temperature;
  std::vector<std::uint8_t> solid;

  static RVec<Dim> face_offset(int axis) {
    RVec<Dim> o(0.5);
    o[axis] = 0.0;
    return o;
  }
  std::ptrdiff_t cell_count() const { return volume<Dim>(n); }
  std::ptrdiff_t cell_index(const IVec<Dim>& c) const { return density.index(c); }
  bool inside(const IVec<Dim>& c) const {
    for (int a = 0; a < Dim; ++a)
      if (c[a] < 0 || c[a] >= n[a]) return false;
    return true;
  }
  bool solid_cell(const IVec<Dim>& c) const {
    return !inside(c) || solid[static_cast<std::size_t>(cell_index(c))] != 0;
  }
  bool has_solids() const {
    for (auto s : solid)
      if (s) return true;
    return false;
  }
  // Face c of axis a separates cells c - e_a and c.
  bool boundary_face(int axis, const IVec<Dim>& c) const {
    if (c[axis] == 0 || c[axis] == n[axis]) return true;
    return solid_cell(c) || solid_cell(c - unit<Dim>(axis));
  }
  RVec<Dim> cell_center(const IVec<Dim>& c) const {
    RVec<Dim> x;
    for (int a = 0; a < Dim; ++a) x[a] = (c[a] + 0.5) * h;
    return x;
  }
  RVec<Dim> face_center(int axis, const IVec<Dim>& c) const {
    RVec<Dim> x = cell_center(c);
    x[axis] -= 0.5 * h;
    return x;
  }
  RVec<Dim> domain_size() const {
    RVec<Dim> s;
    for (int a = 0; a < Dim; ++a) s[a] = n[a] * h;
    return s;
  }
  // Velocity at x, each component interpolated (bi/tri)linearly from its faces (§2.4).
  RVec<Dim> velocity_at(const RVec<Dim>& x) const {
    RVec<Dim> u;
    const double inv_h = 1.0 / h;
    for (int a = 0; a < Dim; ++a) u[a] = sample_linear(vel[a], x, inv_h);
    return u;
  }

  // Seed eq. (5)-(8): ∇·u ≈ Σ_a (u_a(c + e_a) − u_a(c)) / h, from the raw face values
  // (boundary faces hold their prescribed values).
  double divergence(const IVec<Dim>& c) const {
    double d = 0.0;
    for (int a = 0; a < Dim; ++a) d += vel[a](c + unit<Dim>(a)) - vel[a](c);
    return d / h;
  }
  double divergence(std::ptrdiff_t cell) const { return divergence(density.coord(cell)); }
  // f(i, divergence(c)) for the n[0] cells c = (i, j[, k]) of the row of `row` (row[0] is
  // ignored): the same terms in the same order, with the face rows read as arrays instead of
  // indexing each face.
  template <class F>
  void for_row_divergence(IVec<Dim> row, F&& f) const {
    row[0] = 0;
    const double* lo[Dim];
    const double* hi[Dim];
    for (int a = 0; a < Dim; ++a) {
      lo[a] = vel[a].data.data() + vel[a].index(row);
      hi[a] = a == 0 ? lo[a] + 1 : vel[a].data.data() + vel[a].index(row + unit<Dim>(a));
    }
    for (int i = 0; i < n[0]; ++i) {
      double d = 0.0;
      for (int a = 0; a < Dim; ++a) d += hi[a][i] - lo[a][i];
      f(i, d / h);
    }
  }
  // Cell (0, j[, k]) of row r (rows numbered as the cells, axis 1 fastest).
  IVec<Dim> row_start(std::ptrdiff_t r) const { return density.coord(r * n[0]); }
  std::ptrdiff_t row_count() const { return cell_count() / n[0]; }

  // max over fluid cells of |∇·u|.
  double max_abs_divergence() const {
    std::vector<double> row_max(static_cast<std::size_t>(row_count()));
    maybe_parallel_for(row_count(), cell_count(), [&](std::ptrdiff_t r) {
      const std::uint8_t* s = solid.data() + r * n[0];
      double m = 0.0;
      for_row_divergence(row_start(r), [&](int i, double d) { m = std::max(m, s[i] ? 0.0 : std::abs(d)); });
      row_max[static_cast<std::size_t>(r)] = m;
    });
    double m = 0.0;
    for (double v : row_max) m = std::max(m, v);
    return m;
  }
  // Σ ρ_smoke h^Dim (smoke mass).
  double smoke_mass() const {
    return blocked_sum(density.count(), [&](std::ptrdiff_t i) { return density.data[i]; }) *
           std::pow(h, Dim);
  }
  // ½ Σ_faces u² h^Dim (each component on its own faces; a Riemann sum of ½∫|u|²).
  double kinetic_energy() const {
    double e = 0.0;
    for (int a = 0; a < Dim; ++a) {
      const Field<Dim>& f = vel[a];
      e += blocked_sum(f.count(), [&](std::ptrdiff_t i) { return f.data[i] * f.data[i]; });
    }
    return 0.5 * e * std::pow(h, Dim);
  }
  // Largest |u| component over all faces; NaN propagates (returns NaN when any face is NaN).
  double max_speed() const {
    double m = 0.0;
    for (int a = 0; a < Dim; ++a) {
      const Field<Dim>& f = vel[a];
      const double ma = blocked_max(f.count(), [&](std::ptrdiff_t i) {
        const double v = std::abs(f.data[i]);
        return std::isnan(v) ? INFINITY : v;
      }, 0.0);
      m = std::max(m, ma);
    }
    return m;
  }
};

}  // namespace lumiflow::euler
