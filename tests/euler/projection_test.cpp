// Projection oracles (seed eq. (9)-(16)): a discrete gradient is removed, a discretely
// divergence-free field is left unchanged, projection is idempotent, a converged solve leaves
// max|∇·u| below tolerance, a height-only force is balanced (hydrostatic rest), no flow
// through solids, same bits for 1 and 2 threads.
#include <gtest/gtest.h>

#include <cmath>

#include "euler/projection/projection.h"
#include "test_util.h"

namespace lumiflow::euler {
namespace {

ProjectionParams params(const std::string& solver = "mgpcg", double tol = 1e-10) {
  ProjectionParams p;
  p.poisson.solver = solver;
  p.poisson.tolerance = tol;
  return p;
}

double max_speed_of(const MacGrid<2>& g) { return g.max_speed(); }

TEST(Projection, GradientOfPotentialVanishes) {
  MacGrid<2> g({40, 32}, 0.5);
  test::add_plate(g);
  auto phi = [](const RVec<2>& x) { return std::sin(0.3 * x[0]) * std::cos(0.2 * x[1]) + 0.01 * x[0] * x[1]; };
  for (int a = 0; a < 2; ++a)
    for (std::ptrdiff_t id = 0; id < g.vel[a].count(); ++id) {
      const IVec<2> f = g.vel[a].coord(id);
      if (g.boundary_face(a, f)) continue;
      const IVec<2> lo = f - unit<2>(a);
      g.vel[a].data[static_cast<std::size_t>(id)] = (phi(g.cell_center(f)) - phi(g.cell_center(lo))) / g.h;
    }
  ASSERT_GT(g.max_speed(), 0.05);
  Projection<2> proj(params());
  proj.project(g, 0.01, 1.3);
  EXPECT_LT(max_speed_of(g), 1e-8);
}

TEST(Projection, DivergenceFreeFieldUnchanged) {
  // u = ∂ψ/∂y, v = −∂ψ/∂x from a node stream function ψ that vanishes on the walls.
  const int n = 32;
  MacGrid<2> g({n, n}, 1.0 / n);
  auto psi = [&](int i, int j) {
    const double x = double(i) / n, y = double(j) / n;
    return std::sin(M_PI * x) * std::sin(M_PI * y) * (1 + x);
  };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i <= n; ++i) g.vel[0]({i, j}) = (psi(i, j + 1) - psi(i, j)) * n;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i < n; ++i) g.vel[1]({i, j}) = -(psi(i + 1, j) - psi(i, j)) * n;
  EXPECT_LT(g.max_abs_divergence(), 1e-12);
  const MacGrid<2> before = g;
  Projection<2> proj(params());
  proj.project(g, 0.01, 1.3);
  EXPECT_LT(test::max_face_difference(g, before), 1e-12);
}

TEST(Projection, IdempotentAndConverged) {
  for (const std::string solver : {"mgpcg", "mic_pcg", "cg"}) {
    MacGrid<2> g({48, 40}, 0.5);
    test::add_plate(g);
    test::random_velocity(g, 1);
    Projection<2> proj(params(solver, 1e-10));
    const ProjectionStats s1 = proj.project(g, 0.01, 1.3);
    EXPECT_TRUE(s1.poisson.converged) << solver;
    EXPECT_LT(s1.max_divergence_after, 1e-7 * s1.max_divergence_before) << solver;
    const MacGrid<2> once = g;
    proj.project(g, 0.01, 1.3);
    EXPECT_LT(test::max_face_difference(g, once), 1e-8) << solver;
  }
}

TEST(Projection, Converged3D) {
  MacGrid<3> g({12, 16, 16}, 0.5);
  test::add_cube(g);
  test::random_velocity(g, 2);
  Projection<3> proj(params("mgpcg", 1e-10));
  const ProjectionStats s = proj.project(g, 0.01, 1.3);
  EXPECT_LT(s.max_divergence_after, 1e-7 * s.max_divergence_before);
}

TEST(Projection, HydrostaticRest) {
  // A force that depends on height only, f(y) = 3 + sin y, applied for one step: the pressure
  // gradient balances it and the fluid stays at rest.
  MacGrid<2> g({30, 30}, 0.5);
  test::add_plate(g);
  const double dt = 0.01;
  for (std::ptrdiff_t id = 0; id < g.vel[1].count(); ++id) {
    const IVec<2> f = g.vel[1].coord(id);
    if (!g.boundary_face(1, f)) g.vel[1].data[static_cast<std::size_t>(id)] += dt * (3 + std::sin(g.face_center(1, f)[1]));
  }
  Projection<2> proj(params());
  proj.project(g, dt, 1.3);
  EXPECT_LT(g.max_speed(), 1e-9);
}

TEST(Projection, NoFlowThroughSolids) {
  MacGrid<3> g({10, 12, 12}, 0.5);
  test::add_cube(g);
  test::random_velocity(g, 3);
  Projection<3> proj(params());
  proj.project(g, 0.01, 1.3);
  for (int a = 0; a < 3; ++a)
    for (std::ptrdiff_t id = 0; id < g.vel[a].count(); ++id)
      if (g.boundary_face(a, g.vel[a].coord(id))) {
        EXPECT_EQ(g.vel[a].data[static_cast<std::size_t>(id)], 0.0);
      }
}

TEST(Projection, SameBitsForOneAndTwoThreads) {
  MacGrid<2> g0({320, 256}, 0.5);  // > kParallelCells: the loops run in parallel
  test::add_plate(g0);
  test::random_velocity(g0, 4);
  for (const std::string solver : {"jacobi_undamped", "mgpcg", "sor"}) {
    MacGrid<2> a = g0, b = g0;
    ProjectionStats sa, sb;
    {
      ThreadScope t(1);
      ProjectionParams pp = params(solver, 1e-6);
      pp.poisson.max_iterations = 40;
      Projection<2> p(pp);
      sa = p.project(a, 0.01, 1.3);
    }
    {
      ThreadScope t(2);
      ProjectionParams pp = params(solver, 1e-6);
      pp.poisson.max_iterations = 40;
      Projection<2> p(pp);
      sb = p.project(b, 0.01, 1.3);
    }
    for (int d = 0; d < 2; ++d) EXPECT_EQ(a.vel[d].data, b.vel[d].data) << solver;
    EXPECT_EQ(sa.poisson.iterations, sb.poisson.iterations);
    EXPECT_EQ(sa.max_divergence_after, sb.max_divergence_after);
  }
}

}  // namespace
}  // namespace lumiflow::euler
