// Oracles of the incompressible solvers (DFSPH, IISPH), 2D and 3D:
//  - a hydrostatic tank with wall particles comes to rest with a mean compression within the
//    solver's tolerance and a pressure within 2 % of ρ0 g (H − y) (the weight of the fluid
//    above per unit area) below the free-surface layer and away from the walls: the layer
//    averages of the pressure over the last 0.1 s, fitted to that profile (least squares), and
//    each layer within a few per cent (incompressible_tank3d_test.cpp: 3D). On a lattice the pressure
//    that holds the fluid is ρ0 g (H − y) / S with S = −Σ_j V x_j ∂W/∂x; the cubic spline at
//    h = 2 spacings has S within 2 % of 1. The particles' pressures alternate from layer to layer
//    as the rows of the settled packing do; the SPH interpolant of the pressure (Shepard form,
//    against the same interpolant of the reference) is within 2 % in every layer (2D);
//  - the warm start lowers the iteration counts of a dam break, and so does DFSPH's
//    over-relaxed constant-density solve;
//  - a divergence-free initial field (rigid translation, no gravity) stays divergence-free;
//  - 1 and 2 threads give the same bits (a scene above the parallel grain size);
//  - a solve stopped by its iteration cap, and a blow-up, are reported with step and phase.
// Also: WCSPH's CFL rule includes the speed of sound.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "core/blowup.h"
#include "core/parallel.h"
#include "sph/dfsph/dfsph.h"
#include "sph/iisph/iisph.h"
#include "sph/wcsph/wcsph.h"
#include "incompressible_tank.h"

namespace lumiflow::sph {
namespace {

TEST(IncompressibleHydrostatic, Dfsph2D) {
  const PressureSolveParams q;
  const TankResult r = settle<2>(Method::Dfsph, tank<2>(0.4, 0.4, 0.02, 2.0, KernelKind::CubicSpline), q, 1.0);
  print("DFSPH 2D tank", r);
  expect_at_rest(r, q, 0.01, 0.02, 0.06);  // measured 0.0041 m/s, 9.96e-5, 1.0115, 0.042
  EXPECT_LT(r.max_interpolated_layer_error, 0.02);  // measured 0.0139
}

TEST(IncompressibleHydrostatic, Iisph2D) {
  const PressureSolveParams q;
  const TankResult r = settle<2>(Method::Iisph, tank<2>(0.4, 0.4, 0.02, 2.0, KernelKind::CubicSpline), q, 1.0);
  print("IISPH 2D tank", r);
  expect_at_rest(r, q, 0.01, 0.02, 0.06);  // measured 0.0038 m/s, 9.98e-5, 1.0116, 0.045
  EXPECT_LT(r.max_interpolated_layer_error, 0.02);  // measured 0.0134
}

// The 2D dam break of the sph_solvers experiment (a = 0.4 m, 800 particles, cubic spline: with
// poly6's gradient, which vanishes at short range, IISPH blows up at step 59 of this flow).
WcsphParams dambreak2d() {
  WcsphParams p;
  p.density_kernel = KernelKind::CubicSpline;
  p.pressure_kernel = KernelKind::CubicSpline;
  p.dam_a = 0.4;
  p.tank_length = 2.4;
  p.tank_height = 1.2;
  p.gravity = {0.0, -9.81};
  p.walls = WallModel::Particles;
  p.mass_rule = MassRule::Lattice;
  p.viscosity_form = ViscosityForm::Muller;
  p.viscosity = 20.0;
  p.time_step = TimeStepRule::Cfl;
  p.dt = 5e-3;
  return p;
}

struct IterationTotals {
  long density = 0, divergence = 0;
};

template <int Dim>
IterationTotals iterations(Method m, const WcsphParams& p, bool warm, int steps, double density_relaxation = 1.0) {
  PressureSolveParams q;
  q.warm_start = warm;
  q.density_relaxation = density_relaxation;
  q.divergence_tolerance = 1e-4;  // so that the divergence solve iterates in this flow
  q.max_iterations = 1000;
  auto s = make<Dim>(m, p, q);
  IterationTotals t;
  for (int k = 0; k < steps; ++k) {
    s->step();
    t.density += s->last_solve().density_iterations;
    t.divergence += s->last_solve().divergence_iterations;
  }
  return t;
}

TEST(IncompressibleSolvers, WarmStartLowersIterations) {
  for (Method m : {Method::Dfsph, Method::Iisph}) {
    const IterationTotals cold = iterations<2>(m, dambreak2d(), false, 50);
    const IterationTotals warm = iterations<2>(m, dambreak2d(), true, 50);
    std::printf("%s, 50 steps of the 2D dam break: density iterations %ld cold, %ld warm; divergence %ld cold, %ld warm\n",
                m == Method::Dfsph ? "DFSPH" : "IISPH", cold.density, warm.density, cold.divergence, warm.divergence);
    EXPECT_LT(warm.density, cold.density);
    if (m == Method::Dfsph) {
      EXPECT_LT(warm.divergence, cold.divergence);
    }
  }
}

// DFSPH's over-relaxed constant-density solve (density_relaxation > 1) needs fewer iterations
// on the 2D dam break than the paper's unrelaxed one.
TEST(IncompressibleSolvers, OverRelaxationLowersDensityIterations) {
  const IterationTotals plain = iterations<2>(Method::Dfsph, dambreak2d(), true, 50);
  const IterationTotals relaxed = iterations<2>(Method::Dfsph, dambreak2d(), true, 50, 1.3);
  std::printf("DFSPH, 50 steps of the 2D dam break: density iterations %ld unrelaxed, %ld with relaxation 1.3\n",
              plain.density, relaxed.density);
  EXPECT_LT(relaxed.density, plain.density);
}

// A block moving rigidly, no gravity, no walls in reach: Dρ/Dt = 0 for every particle, so no
// solve has anything to correct; after 20 steps every velocity is the initial one and the
// divergence error is zero (to round-off).
template <int Dim>
void rigid_translation(Method m) {
  WcsphParams p;
  p.dim = Dim;
  p.box_lo.assign(Dim, -10.0);
  p.box_hi.assign(Dim, 10.0);
  p.gravity.assign(Dim, 0.0);
  std::vector<double> u(Dim, 0.0);
  u[0] = 0.5;
  u[1] = -0.25;
  p.blocks = {{std::vector<double>(Dim, -0.1), std::vector<double>(Dim, 0.1), u}};
  p.mass_rule = MassRule::Lattice;
  p.viscosity_form = ViscosityForm::Muller;
  p.time_step = TimeStepRule::Cfl;
  p.dt = 5e-3;
  auto s = make<Dim>(m, p, PressureSolveParams{});
  for (int k = 0; k < 20; ++k) {
    s->step();
    EXPECT_LE(s->last_solve().divergence_error, 1e-12);
    EXPECT_LE(s->last_solve().density_error, 1e-12);
  }
  double dev = 0;
  for (const auto& v : s->fluid().v) {
    dev = std::max(dev, std::abs(v[0] - 0.5));
    dev = std::max(dev, std::abs(v[1] + 0.25));
  }
  EXPECT_LT(dev, 1e-12);
  if (m == Method::Dfsph) {
    EXPECT_LE(static_cast<const Dfsph<Dim>&>(*s).divergence_error(s->last_dt()), 1e-12);
  }
}

TEST(IncompressibleSolvers, DivergenceFreeFieldStaysDivergenceFree) {
  rigid_translation<2>(Method::Dfsph);
  rigid_translation<3>(Method::Dfsph);
  rigid_translation<2>(Method::Iisph);
  rigid_translation<3>(Method::Iisph);
}

// 70 × 70 particles (above the parallel grain size): the dam break with a = 0.7 m.
template <int Dim>
std::pair<std::vector<Vec<Dim>>, std::vector<Vec<Dim>>> end_state(Method m, int threads) {
  ThreadScope scope(threads);
  WcsphParams p = dambreak2d();
  p.dam_a = 0.7;
  p.tank_length = 4.2;
  p.tank_height = 1.4;
  p.spacing = 0.01;
  p.h = 0.02;
  PressureSolveParams q;  // short solves: the bits, not the convergence, are under test
  q.max_iterations = 10;
  q.max_divergence_iterations = 10;
  auto s = make<Dim>(m, p, q);
  EXPECT_GE(s->fluid().size(), 4096u);
  for (int k = 0; k < 5; ++k) s->step();
  return {s->fluid().x, s->fluid().v};
}

TEST(IncompressibleSolvers, SameBitsForOneAndTwoThreads) {
  for (Method m : {Method::Dfsph, Method::Iisph}) {
    const auto one = end_state<2>(m, 1), two = end_state<2>(m, 2);
    EXPECT_TRUE(one.first == two.first);
    EXPECT_TRUE(one.second == two.second);
  }
}

TEST(IncompressibleSolvers, IterationCapIsReportedWithStepAndPhase) {
  PressureSolveParams q;
  q.max_iterations = 1;
  q.max_divergence_iterations = 1;
  q.warm_start = false;
  for (Method m : {Method::Dfsph, Method::Iisph}) {
    auto s = make<2>(m, dambreak2d(), q);
    for (int k = 0; k < 40 && s->unconverged_solves() == 0; ++k) s->step();
    ASSERT_GT(s->unconverged_solves(), 0);
    const UnconvergedSolve& u = s->first_unconverged();
    EXPECT_GE(u.step, 0);
    EXPECT_LT(u.step, 40);
    EXPECT_EQ(u.iterations, 1);
    EXPECT_GT(u.error, u.tolerance);
    if (m == Method::Dfsph) {
      EXPECT_TRUE(u.phase == "density_solve" || u.phase == "divergence_solve") << u.phase;
    } else {
      EXPECT_EQ(u.phase, "pressure_solve");
    }
  }
  // With a cap of 1,000 the same run converges every step (the default 100 is reached in the
  // first steps, while the solve builds the column's pressure from nothing).
  q = PressureSolveParams{};
  q.max_iterations = 1000;
  for (Method m : {Method::Dfsph, Method::Iisph}) {
    auto s = make<2>(m, dambreak2d(), q);
    for (int k = 0; k < 40; ++k) s->step();
    EXPECT_EQ(s->unconverged_solves(), 0);
  }
}

// A non-finite velocity of one particle is reported at step 0: in "non_pressure_forces" (its
// neighbours' viscosity), or without viscosity in the solve's phase, whose error is not finite
// (fixed dt: the CFL maximum would be NaN too).
TEST(IncompressibleSolvers, BlowUpIsReportedWithStepAndPhase) {
  for (Method m : {Method::Dfsph, Method::Iisph})
    for (double viscosity : {20.0, 0.0}) {
      WcsphParams p = dambreak2d();
      p.time_step = TimeStepRule::Fixed;
      p.dt = 1e-3;
      p.viscosity = viscosity;
      std::unique_ptr<SphSolver<2>> s = make<2>(m, p, PressureSolveParams{});
      s->fluid().v[5] = Vec2(std::nan(""), 0.0);
      try {
        s->step();
        ADD_FAILURE() << "no blow-up";
      } catch (const BlowUpError& e) {
        EXPECT_EQ(e.step(), 0);
        const std::string solve = m == Method::Dfsph ? "density_solve" : "pressure_solve";
        EXPECT_EQ(e.phase(), viscosity > 0 ? "non_pressure_forces" : solve) << e.what();
      }
    }
}

// The incompressible CFL step: cfl · spacing / v_max within [dt_min, dt].
TEST(IncompressibleSolvers, CflTimeStepOnVelocity) {
  WcsphParams p;
  p.gravity = {0.0, 0.0};
  p.blocks = {{{-0.2, -0.2}, {0.2, 0.2}, {2.0, 0.0}}};
  p.time_step = TimeStepRule::Cfl;
  p.cfl = 0.4;
  p.dt = 0.05;
  PressureSolveParams q;
  Dfsph<2> s(p, q, 0);
  s.step();
  EXPECT_DOUBLE_EQ(s.last_dt(), 0.4 * 0.02 / 2.0);
  q.dt_min = 0.01;
  Dfsph<2> slow(p, q, 0);
  slow.step();
  EXPECT_DOUBLE_EQ(slow.last_dt(), 0.01);
}

// WCSPH's CFL rule is dt = min(dt, cfl h / (c0 + v_max)): at rest the speed of sound alone
// bounds the step (a velocity-only rule would take the whole dt and explode).
TEST(Wcsph, CflTimeStepIncludesTheSoundSpeed) {
  WcsphParams p;
  p.gravity = {0.0, 0.0};
  p.blocks = {{{-0.2, -0.2}, {0.2, 0.2}, {0.0, 0.0}}};
  p.pressure_scale = PressureScale::SoundSpeed;
  p.sound_speed = 40.0;
  p.time_step = TimeStepRule::Cfl;
  p.cfl = 0.4;
  p.dt = 0.01;
  Wcsph<2> s(p, 0);
  s.step();
  EXPECT_DOUBLE_EQ(s.last_dt(), 0.4 * 0.04 / 40.0);
  p.blocks[0].velocity = {10.0, 0.0};
  Wcsph<2> moving(p, 0);
  moving.step();
  EXPECT_DOUBLE_EQ(moving.last_dt(), 0.4 * 0.04 / (40.0 + 10.0));
}

}  // namespace
}  // namespace lumiflow::sph
