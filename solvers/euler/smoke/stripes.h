// The period-2 stripe measure of a smoke scene with solids: the share of the energy of the
// density and of each face-velocity component in the Nyquist mode along x (grid/nyquist.h),
// over the layer of cells under the first solid box (README.md#period-2-stripes).
//
//   layer   the kStripeLayerDepth cell rows under the box (fewer at the floor), along x from the
//           middle of the box to one column past its high end (the plume meets the left half of
//           the seed's plate; stripes formed under the right half and in the vortex past the
//           end), the box's own extent on the other horizontal axis (3D)
//   faces   velocity component a uses the faces with the same indices as the layer's cells
//           (face i of axis 0 is the left face of cell i)
//
// The source's one-cell jet is itself a grid-scale feature, which is why the layer leaves the
// left half of the plate out: over the whole plate the jet's own Nyquist share (2.9e-3 of v in
// the seed's run with linear density) would hide the stripes.
#pragma once
#include <algorithm>
#include <array>

#include "euler/advection/advection.h"
#include "euler/grid/mac_grid.h"
#include "euler/grid/nyquist.h"
#include "euler/smoke/scene.h"

namespace lumiflow::euler {

inline constexpr int kStripeLayerDepth = 8;

// The layer under scene.solids.front(); an empty box when the scene has no solids.
template <int Dim>
SampleBox<Dim> stripe_layer(const Scene<Dim>& scene) {
  SampleBox<Dim> box{IVec<Dim>(0), IVec<Dim>(0)};
  if (scene.solids.empty()) return box;
  const SolidBox<Dim>& b = scene.solids.front();
  constexpr int up = Dim - 1;
  box.lo[0] = (b.lo[0] + b.hi[0] + 1) / 2;
  box.hi[0] = std::min(b.hi[0] + 2, scene.size[0]);
  for (int a = 1; a < up; ++a) {
    box.lo[a] = b.lo[a];
    box.hi[a] = b.hi[a] + 1;
  }
  box.lo[up] = std::max(0, b.lo[up] - kStripeLayerDepth);
  box.hi[up] = b.lo[up];
  return box;
}

template <int Dim>
struct StripeEnergy {
  double density = 0.0;                 // Nyquist share of ρ_smoke in the layer
  std::array<double, Dim> velocity{};   // ... of each face component
};

template <int Dim>
StripeEnergy<Dim> stripe_energy(const MacGrid<Dim>& g, const SampleBox<Dim>& layer) {
  StripeEnergy<Dim> e;
  e.density = nyquist_fraction_x(g.density, layer.lo, layer.hi);
  for (int a = 0; a < Dim; ++a) e.velocity[static_cast<std::size_t>(a)] = nyquist_fraction_x(g.vel[a], layer.lo, layer.hi);
  return e;
}

}  // namespace lumiflow::euler
