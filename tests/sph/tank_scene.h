// The closed tank of the hydrostatic oracles (hydrostatic_test.cpp for WCSPH,
// incompressible_tank.h for DFSPH and IISPH): a box of width `width` on its Dim−1 horizontal
// axes and 2 × height high, one block of fluid `height` deep at rest on the floor, gravity
// −9.81 m/s² along y, wall particles, the lattice mass rule and Müller's viscosity form. Each
// oracle sets its own kernels, viscosity, pressure scale and time step on top.
#pragma once
#include <vector>

#include "sph/wcsph/wcsph_params.h"

namespace lumiflow::sph {

template <int Dim>
WcsphParams closed_tank(double width, double height, double spacing, double h_ratio) {
  WcsphParams p;
  p.dim = Dim;
  p.spacing = spacing;
  p.h = h_ratio * spacing;
  p.box_lo.assign(Dim, 0.0);
  p.box_hi.assign(Dim, width);
  p.box_hi[1] = 2 * height;
  std::vector<double> top(Dim, width);
  top[1] = height;
  p.blocks = {{std::vector<double>(Dim, 0.0), top, {}}};
  p.gravity.assign(Dim, 0.0);
  p.gravity[1] = -9.81;
  p.walls = WallModel::Particles;
  p.mass_rule = MassRule::Lattice;
  p.viscosity_form = ViscosityForm::Muller;
  return p;
}

}  // namespace lumiflow::sph
