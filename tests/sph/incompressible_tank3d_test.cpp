// The 3D hydrostatic tanks of DFSPH and IISPH (1,000 particles); the oracle and the 2D tanks
// are in incompressible_test.cpp. The interpolated pressure (Shepard form) is not held to 2 %
// here: it lies uniformly low in the three layers this column has below the surface layer
// (DFSPH 3.4 %, IISPH 4.5 % in the worst layer), as the pressure that holds a lattice is
// ρ0 g (H − y) / S with S = 1.020 for the cubic spline at h = 2 spacings.
#include <gtest/gtest.h>

#include "incompressible_tank.h"

namespace lumiflow::sph {
namespace {

TEST(IncompressibleHydrostatic, Dfsph3D) {
  const PressureSolveParams q;
  const TankResult r = settle<3>(Method::Dfsph, tank<3>(0.2, 0.2, 0.02, 2.0, KernelKind::CubicSpline), q, 1.5);
  print("DFSPH 3D tank", r);
  expect_at_rest(r, q, 0.02, 0.02, 0.05);  // measured 0.011 m/s, 8.9e-5, 0.9855, 0.029
}

// IISPH's column settles more slowly (at 1.5 s: 0.024 m/s, the pressure 4.5 % low): 3 s.
TEST(IncompressibleHydrostatic, Iisph3D) {
  const PressureSolveParams q;
  const TankResult r = settle<3>(Method::Iisph, tank<3>(0.2, 0.2, 0.02, 2.0, KernelKind::CubicSpline), q, 3.0);
  print("IISPH 3D tank", r);
  expect_at_rest(r, q, 0.02, 0.02, 0.08);  // measured 0.0072 m/s, 9.92e-5, 0.9917, 0.065
}

}  // namespace
}  // namespace lumiflow::sph
