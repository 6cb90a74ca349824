// A sampled scalar field on a regular lattice: values at positions (index + offset) * h.
//
// Cell-centred fields (density, temperature, pressure) have offset 0.5 on every axis; the
// MAC face field of axis a has offset 0 on axis a and 0.5 on the others (seed report §3.1:
// U on left faces, V on bottom faces, W on bottom-in-z faces). Storage is row-major with
// axis 0 fastest (i + j*nx + k*nx*ny), as the framework's 2D grids (docs/seed.md#fluid-mac-grid);
// the framework's 3D "j slowest" order is a storage detail that does not change results.
#pragma once
#include <cstddef>
#include <vector>

#include "core/vec.h"

namespace lumiflow::euler {

template <int Dim>
using IVec = Vec<Dim, int>;
template <int Dim>
using RVec = Vec<Dim, double>;

template <int Dim>
inline std::ptrdiff_t volume(const IVec<Dim>& n) {
  std::ptrdiff_t v = 1;
  for (int a = 0; a < Dim; ++a) v *= n[a];
  return v;
}

template <int Dim>
inline IVec<Dim> unit(int axis) {
  IVec<Dim> e(0);
  e[axis] = 1;
  return e;
}

template <int Dim>
struct Field {
  IVec<Dim> size{};       // samples per axis
  RVec<Dim> offset{};     // sample position offset, in cells
  std::vector<double> data;

  Field() = default;
  Field(const IVec<Dim>& n, const RVec<Dim>& off, double fill = 0.0)
      : size(n), offset(off), data(static_cast<std::size_t>(volume<Dim>(n)), fill) {}

  std::ptrdiff_t stride(int axis) const {
    std::ptrdiff_t s = 1;
    for (int a = 0; a < axis; ++a) s *= size[a];
    return s;
  }
  std::ptrdiff_t index(const IVec<Dim>& c) const {
    std::ptrdiff_t id = 0, s = 1;
    for (int a = 0; a < Dim; ++a) {
      id += c[a] * s;
      s *= size[a];
    }
    return id;
  }
  IVec<Dim> coord(std::ptrdiff_t id) const {
    IVec<Dim> c;
    for (int a = 0; a < Dim; ++a) {
      c[a] = static_cast<int>(id % size[a]);
      id /= size[a];
    }
    return c;
  }
  double& operator()(const IVec<Dim>& c) { return data[static_cast<std::size_t>(index(c))]; }
  double operator()(const IVec<Dim>& c) const { return data[static_cast<std::size_t>(index(c))]; }
  std::ptrdiff_t count() const { return static_cast<std::ptrdiff_t>(data.size()); }
};

}  // namespace lumiflow::euler
