// Grid refinement of a smoke scene and the restriction of a finer run's fields onto a coarser
// grid, for comparing runs of one physical scene at different resolutions.
//
// refine_scene(s, r): r times the cells per axis, cell size h/r; every source cell becomes
// its r^Dim sub-cells (same density, temperature and face velocity) and every solid box the
// sub-cells it covers, so the sources and solids occupy the same region of space.
// restrict_cells: a cell of the coarse grid is the mean of the r^Dim fine cells inside it.
// restrict_faces: a coarse face of axis a lies on a plane of fine faces; its velocity is the
// mean of the r^(Dim−1) fine faces that tile it (the flux through it divided by its area).
#pragma once
#include <stdexcept>
#include <vector>

#include "euler/grid/mac_grid.h"
#include "euler/smoke/scene.h"

namespace lumiflow::euler {

template <int Dim>
Scene<Dim> refine_scene(const Scene<Dim>& s, int r) {
  Scene<Dim> out;
  out.size = s.size * r;
  out.cell_size = s.cell_size / r;
  IVec<Dim> block(r);
  for (const SmokeSource<Dim>& src : s.sources)
    for (std::ptrdiff_t k = 0; k < volume<Dim>(block); ++k) {
      SmokeSource<Dim> sub = src;
      std::ptrdiff_t rest = k;
      for (int a = 0; a < Dim; ++a) {
        sub.cell[a] = src.cell[a] * r + static_cast<int>(rest % r);
        rest /= r;
      }
      out.sources.push_back(sub);
    }
  for (const SolidBox<Dim>& b : s.solids) out.solids.push_back({b.lo * r, b.hi * r + IVec<Dim>(r - 1)});
  return out;
}

// Each coarse sample of size n: the mean of the block of fine samples at coarse·r, `block`
// samples per axis, added in the order of the block's linear index.
template <int Dim>
Field<Dim> average_blocks(const Field<Dim>& fine, const IVec<Dim>& n, const IVec<Dim>& block, int r) {
  Field<Dim> coarse(n, fine.offset);
  const std::ptrdiff_t samples = volume<Dim>(block);
  const double inv = 1.0 / static_cast<double>(samples);
  for (std::ptrdiff_t id = 0; id < coarse.count(); ++id) {
    const IVec<Dim> c = coarse.coord(id);
    double sum = 0;
    for (std::ptrdiff_t k = 0; k < samples; ++k) {
      IVec<Dim> f;
      std::ptrdiff_t rest = k;
      for (int a = 0; a < Dim; ++a) {
        f[a] = c[a] * r + static_cast<int>(rest % block[a]);
        rest /= block[a];
      }
      sum += fine(f);
    }
    coarse.data[static_cast<std::size_t>(id)] = sum * inv;
  }
  return coarse;
}

// fine (n·r samples per axis of a cell field) → coarse (n per axis).
template <int Dim>
Field<Dim> restrict_cells(const Field<Dim>& fine, int r) {
  IVec<Dim> n;
  for (int a = 0; a < Dim; ++a) {
    if (fine.size[a] % r != 0) throw std::invalid_argument("restrict_cells: size not a multiple of the factor");
    n[a] = fine.size[a] / r;
  }
  return average_blocks(fine, n, IVec<Dim>(r), r);
}

// The faces of `axis`: fine has n[axis]·r + 1 samples along it and n[b]·r along the others.
template <int Dim>
Field<Dim> restrict_faces(const Field<Dim>& fine, int axis, int r) {
  IVec<Dim> n;
  for (int a = 0; a < Dim; ++a) {
    const int cells = a == axis ? fine.size[a] - 1 : fine.size[a];
    if (cells % r != 0) throw std::invalid_argument("restrict_faces: size not a multiple of the factor");
    n[a] = cells / r + (a == axis ? 1 : 0);
  }
  IVec<Dim> block(r);
  block[axis] = 1;  // a coarse face is the mean of the fine faces on it
  return average_blocks(fine, n, block, r);
}

// Height of the smoke's centre of mass above the floor, ∫ρ z dV / ∫ρ dV (0 without smoke).
template <int Dim>
double plume_height(const MacGrid<Dim>& g) {
  constexpr int up = Dim - 1;
  double mass = 0, moment = 0;
  for (std::ptrdiff_t id = 0; id < g.cell_count(); ++id) {
    const double rho = g.density.data[static_cast<std::size_t>(id)];
    mass += rho;
    moment += rho * (g.density.coord(id)[up] + 0.5) * g.h;
  }
  return mass > 0 ? moment / mass : 0.0;
}

}  // namespace lumiflow::euler
