// WCSPH oracles: lattice rest density for both mass rules, momentum conservation of the
// symmetric forces, wall restitution of a single particle, the framework wall variant,
// identical bits for 1 and 2 threads, and blow-up detection (the seed's 3D constants in 2D).
#include <gtest/gtest.h>

#include <cmath>

#include "core/blowup.h"
#include "core/parallel.h"
#include "core/rng.h"
#include "sph/particles/particle_loops.h"
#include "sph/wcsph/wcsph.h"

namespace lumiflow::sph {
namespace {

WcsphParams small_block_2d() {
  WcsphParams p;
  p.blocks = {{{-0.2, -0.2}, {0.2, 0.2}, {0.0, 0.0}}};  // 20 × 20
  return p;
}

// A regular lattice: the interior density is m Σ_j W(|x_j|). With the lattice mass rule it is
// ρ0 to round-off; with the seed's m = ρ0 dx^d it is off by the lattice-sum error of the
// kernel, which we state (h = 2 dx, poly6: 2D +1.46 %, 3D +0.98 %).
TEST(Wcsph, InteriorLatticeDensity) {
  for (MassRule rule : {MassRule::Volume, MassRule::Lattice}) {
    WcsphParams p = small_block_2d();
    p.mass_rule = rule;
    Wcsph<2> s(p, 0);
    s.update_density();
    const double expect = rule == MassRule::Lattice
                              ? 1000.0
                              : 1000.0 * 0.02 * 0.02 * lattice_kernel_sum(Kernel<2>(KernelKind::Poly6, 0.04), 0.02);
    // Particle in the middle of the block (far from the free edges).
    std::size_t mid = 0;
    for (std::size_t i = 0; i < s.fluid().size(); ++i)
      if (length(s.fluid().x[i] - Vec2(0.01, 0.01)) < 1e-9) mid = i;
    EXPECT_NEAR(s.fluid().rho[mid], expect, 1e-9 * expect);
    if (rule == MassRule::Volume) {
      std::printf("2D poly6 h=2dx, volume mass rule: interior rho/rho0 = %.6f\n", expect / 1000.0);
      EXPECT_NEAR(expect / 1000.0, 1.0, 0.05);
    }
  }
  WcsphParams p3;
  p3.dim = 3;
  p3.box_lo = {0, 0, 0};
  p3.box_hi = {0.2, 0.2, 0.2};
  p3.gravity = {0, 0, -9.8};
  p3.blocks = {{{0.0, 0.0, 0.0}, {0.2, 0.2, 0.2}, {0.0, 0.0, 0.0}}};
  p3.mass_rule = MassRule::Lattice;
  Wcsph<3> s3(p3, 0);
  s3.update_density();
  double centre = 0;
  for (std::size_t i = 0; i < s3.fluid().size(); ++i)
    if (length(s3.fluid().x[i] - Vec3(0.09, 0.09, 0.09)) < 1e-9) centre = s3.fluid().rho[i];
  EXPECT_NEAR(centre, 1000.0, 1e-9);
  const double vol3 = 0.02 * 0.02 * 0.02 * lattice_kernel_sum(Kernel<3>(KernelKind::Poly6, 0.04), 0.02);
  std::printf("3D poly6 h=2dx, volume mass rule: interior rho/rho0 = %.6f\n", vol3);
  EXPECT_NEAR(vol3, 1.0, 0.1);
}

// No walls (a box far away), no gravity, random velocities on a jittered block: the
// pressure force (20) and the Müller-form viscosity are pairwise antisymmetric, so the total
// momentum changes only by round-off. The seed's viscosity form (22)/m weights the pair by
// 1/ρ_j only and does not conserve it.
template <int Dim>
Vec<Dim> momentum_drift(ViscosityForm form, KernelKind grad) {
  WcsphParams p;
  p.dim = Dim;
  p.box_lo.assign(Dim, -10.0);
  p.box_hi.assign(Dim, 10.0);
  p.gravity.assign(Dim, 0.0);
  p.blocks = {{std::vector<double>(Dim, -0.1), std::vector<double>(Dim, 0.1), {}}};
  p.jitter = 0.8;
  p.stiffness = 1000.0;
  p.viscosity = 0.05;
  p.viscosity_form = form;
  p.pressure_kernel = grad;
  p.dt = 2e-4;
  Wcsph<Dim> s(p, 3);
  for (std::size_t i = 0; i < s.fluid().size(); ++i) {
    Rng rng(9, {i});
    for (int a = 0; a < Dim; ++a) s.fluid().v[i][a] = rng.uniform(-0.5, 0.5);
  }
  const Vec<Dim> p0 = s.momentum();
  for (int k = 0; k < 40; ++k) s.step();
  const double scale = s.fluid().mass * static_cast<double>(s.fluid().size()) * 0.5;  // M × typical speed
  return (s.momentum() - p0) / scale;
}

TEST(Wcsph, MomentumConservedToRoundOff) {
  for (KernelKind k : {KernelKind::Spiky, KernelKind::Poly6}) {
    const Vec2 d2 = momentum_drift<2>(ViscosityForm::Muller, k);
    const Vec3 d3 = momentum_drift<3>(ViscosityForm::Muller, k);
    EXPECT_LT(length(d2), 1e-13) << kernel_name(k);
    EXPECT_LT(length(d3), 1e-13) << kernel_name(k);
  }
  const Vec2 seed = momentum_drift<2>(ViscosityForm::Massless, KernelKind::Spiky);
  std::printf("relative momentum drift, seed viscosity form: %.3e\n", length(seed));
  EXPECT_GT(length(seed), 1e-9);
}

// A single particle thrown at the floor: clamp walls with restitution 0 leave v_n = 0, with
// 0.7 it leaves with −0.7 v_n (seed §三(六)); the tangential velocity is kept.
TEST(Wcsph, RestitutionOfASingleParticle) {
  for (double e : {0.0, 0.7}) {
    WcsphParams p;
    p.gravity = {0.0, 0.0};
    p.restitution = e;
    p.viscosity = 0.0;
    Wcsph<2> s(p, {Vec2(0.0, -2.02 + 0.001)}, {Vec2(0.3, -2.0)});
    s.step();  // crosses the floor within this step
    EXPECT_DOUBLE_EQ(s.fluid().v[0][1], 2.0 * e);
    EXPECT_DOUBLE_EQ(s.fluid().v[0][0], 0.3);
    EXPECT_GE(s.fluid().x[0][1], -2.02);
    s.step();
    EXPECT_DOUBLE_EQ(s.fluid().v[0][1], 2.0 * e);  // no second bounce
  }
}

// Framework variant (docs/seed.md#fluid-reference-sph): within h of a wall the normal velocity points
// inward and the whole velocity is scaled by 0.7; the position stays in [lo+h+eps, hi−h−eps].
TEST(Wcsph, FrameworkWallVariant) {
  WcsphParams p;
  p.gravity = {0.0, 0.0};
  p.walls = WallModel::Framework;
  p.viscosity = 0.0;
  p.dt = 1e-3;
  Wcsph<2> s(p, {Vec2(0.0, -2.02 + 0.05)}, {Vec2(0.5, -20.0)});
  s.step();  // y = -1.97 - 0.02 = -1.99 < lo + h = -1.98
  EXPECT_DOUBLE_EQ(s.fluid().v[0][1], 0.7 * 20.0);
  EXPECT_DOUBLE_EQ(s.fluid().v[0][0], 0.7 * 0.5);
  EXPECT_DOUBLE_EQ(s.fluid().x[0][1], -2.02 + 0.04 + 1e-5);
}

TEST(Wcsph, SameBitsForOneAndTwoThreads) {
  auto run = [](int threads) {
    ThreadScope scope(threads);
    // 70 × 70 = 4900 particles: above the grain size, so the loops really run in parallel.
    WcsphParams p;
    p.blocks = {{{-0.7, -0.7}, {0.7, 0.7}, {0.5, -1.0}}};
    p.jitter = 1.0;
    Wcsph<2> s(p, 42);
    EXPECT_GE(static_cast<std::ptrdiff_t>(s.fluid().size()), kParallelGrain);
    for (int k = 0; k < 30; ++k) s.step();
    return std::make_pair(s.fluid().x, s.kinetic_energy());
  };
  const auto a = run(1), b = run(2);
  ASSERT_EQ(a.first.size(), b.first.size());
  for (std::size_t i = 0; i < a.first.size(); ++i) ASSERT_EQ(a.first[i], b.first[i]) << i;
  EXPECT_EQ(a.second, b.second);
  // The jitter is seeded: same seed, same particles; another seed, others.
  WcsphParams p = small_block_2d();
  p.jitter = 1.0;
  EXPECT_EQ(Wcsph<2>(p, 42).fluid().x, Wcsph<2>(p, 42).fluid().x);
  EXPECT_NE(Wcsph<2>(p, 42).fluid().x, Wcsph<2>(p, 43).fluid().x);
}

// The renumbering by cells (reorder_every, Z-order and grid order): the same bits for 1 and 2
// threads, the same physics as without it (each particle, found by its id, within round-off
// that the changed summation order lets grow over 30 steps), and the particles really
// renumbered.
TEST(Wcsph, RenumberingKeepsThreadBitsAndPhysics) {
  auto run = [](int threads, int reorder_every, ReorderOrder order) {
    ThreadScope scope(threads);
    WcsphParams p;
    p.blocks = {{{-0.7, -0.7}, {0.7, 0.7}, {0.5, -1.0}}};
    p.jitter = 1.0;
    p.reorder_every = reorder_every;
    p.reorder_order = order;
    Wcsph<2> s(p, 42);
    for (int k = 0; k < 30; ++k) s.step();
    return s.fluid();
  };
  const ParticleSet<2> plain = run(1, 0, ReorderOrder::Morton);
  for (ReorderOrder order : {ReorderOrder::Morton, ReorderOrder::Cells}) {
    const ParticleSet<2> one = run(1, 7, order), two = run(2, 7, order);
    EXPECT_EQ(one.x, two.x);
    EXPECT_EQ(one.v, two.v);
    EXPECT_EQ(one.id, two.id);
    std::size_t moved = 0;
    double worst = 0;
    for (std::size_t k = 0; k < one.size(); ++k) {
      moved += one.id[k] != k;
      worst = std::max(worst, length(one.x[k] - plain.x[one.id[k]]));
    }
    EXPECT_GT(moved, one.size() / 2);
    EXPECT_LT(worst, 1e-9);
    std::printf("renumbering (%s): %zu of %zu particles renumbered, largest position difference %.2e m\n",
                order == ReorderOrder::Morton ? "morton" : "cells", moved, one.size(), worst);
  }
}

// The seed author's first attempt used the 3D constants in 2D: the density comes out ~31×
// too high, the Tait pressure (ρ/ρ0)^7 explodes, and the run must stop with a BlowUpError.
TEST(Wcsph, ThreeDConstantsInTwoDBlowUpAndAreDetected) {
  WcsphParams p = small_block_2d();
  p.kernel_constants = KernelConstants::ThreeDInTwoD;
  p.jitter = 1.0;  // the framework's jitter
  Wcsph<2> s(p, 0);
  try {
    for (int k = 0; k < 100; ++k) s.step();
    FAIL() << "no blow-up";
  } catch (const BlowUpError& e) {
    EXPECT_LT(e.step(), 5);
    EXPECT_NE(e.cause().find("kinetic"), std::string::npos) << e.what();
  }
  // The same scene with the right constants runs.
  WcsphParams ok = small_block_2d();
  Wcsph<2> s2(ok, 0);
  for (int k = 0; k < 100; ++k) s2.step();
  EXPECT_LT(s2.max_density_ratio(), 1.5);
}

TEST(Wcsph, NonFiniteStateIsABlowUp) {
  WcsphParams p = small_block_2d();
  Wcsph<2> s(p, 0);
  s.fluid().v[7][0] = std::nan("");
  EXPECT_THROW(s.step(), BlowUpError);
}

}  // namespace
}  // namespace lumiflow::sph
