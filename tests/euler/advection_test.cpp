// Advection oracles: uniform translation of a linear field is exact; solid-body rotation of a
// smooth blob converges at order ≈ 1 (linear semi-Lagrangian) and ≈ 2 (MacCormack, RK2
// back-trace); linear semi-Lagrangian creates no new extrema.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "core/rng.h"
#include "euler/advection/advection.h"

namespace lumiflow::euler {
namespace {

template <class F>
void fill_velocity(MacGrid<2>& g, F&& f) {
  for (int a = 0; a < 2; ++a)
    for (std::ptrdiff_t id = 0; id < g.vel[a].count(); ++id)
      g.vel[a].data[static_cast<std::size_t>(id)] = f(g.face_center(a, g.vel[a].coord(id)))[a];
}

TEST(Advection, UniformTranslationOfLinearFieldIsExact) {
  MacGrid<2> g({24, 20}, 0.5);
  const RVec<2> u{0.7, -0.4};
  fill_velocity(g, [&](const RVec<2>&) { return u; });
  auto f = [](const RVec<2>& x) { return 2.0 + 0.5 * x[0] - 1.5 * x[1]; };
  for (std::ptrdiff_t c = 0; c < g.cell_count(); ++c) g.density.data[static_cast<std::size_t>(c)] = f(g.cell_center(g.density.coord(c)));
  const double dt = 0.3;
  for (auto scheme : {AdvectionScheme::SemiLagrangian, AdvectionScheme::MacCormack, AdvectionScheme::Bfecc})
    for (auto interp : {Interpolation::Linear, Interpolation::MonotoneCubic}) {
      Field<2> out;
      AdvectionParams p;
      p.scheme = scheme;
      advect(g, g.density, out, dt, p, interp);
      // Away from the walls, where the departure points are clamped: each of the scheme's
      // passes (1 for semi-Lagrangian and MacCormack's output, 3 chained for BFECC) reaches
      // one stencil radius (1 cell linear, 2 cubic) further in.
      const int passes = scheme == AdvectionScheme::Bfecc ? 3 : 1;
      const int margin = 1 + passes * (interp == Interpolation::Linear ? 1 : 2);
      for (int j = std::max(3, margin); j < std::min(17, 20 - margin); ++j)
        for (int i = std::max(3, margin); i < std::min(21, 24 - margin); ++i) {
          const RVec<2> x = g.cell_center({i, j});
          EXPECT_NEAR(out({i, j}), f(x - dt * u), 1e-12) << "scheme " << int(scheme) << " at " << i << "," << j;
        }
    }
}

// L1 error after one full turn of a Gaussian blob in the unit square (ω = 2π, CFL ≈ 0.5).
double rotation_error(int n, AdvectionScheme scheme, Backtrace trace) {
  MacGrid<2> g({n, n}, 1.0 / n);
  const double w = 2 * std::numbers::pi;
  fill_velocity(g, [&](const RVec<2>& x) { return RVec<2>{-w * (x[1] - 0.5), w * (x[0] - 0.5)}; });
  auto blob = [](const RVec<2>& x) {
    const double dx = x[0] - 0.5, dy = x[1] - 0.72;
    return std::exp(-(dx * dx + dy * dy) / (2 * 0.08 * 0.08));
  };
  for (std::ptrdiff_t c = 0; c < g.cell_count(); ++c) g.density.data[static_cast<std::size_t>(c)] = blob(g.cell_center(g.density.coord(c)));
  const Field<2> initial = g.density;
  const int steps = 2 * n;  // dt = 1/(2n): CFL = ω r_max dt / h ≈ 2.2 · 0.5
  const double dt = 1.0 / steps;
  AdvectionParams p;
  p.scheme = scheme;
  p.backtrace = trace;
  Field<2> next;
  for (int s = 0; s < steps; ++s) {
    advect(g, g.density, next, dt, p, Interpolation::Linear);
    g.density.data.swap(next.data);
  }
  double e = 0;
  for (std::size_t i = 0; i < initial.data.size(); ++i) e += std::abs(g.density.data[i] - initial.data[i]);
  return e / static_cast<double>(initial.data.size());
}

TEST(Advection, RotationOrderSemiLagrangianAboutOne) {
  const double e1 = rotation_error(64, AdvectionScheme::SemiLagrangian, Backtrace::Euler);
  const double e2 = rotation_error(128, AdvectionScheme::SemiLagrangian, Backtrace::Euler);
  const double order = std::log2(e1 / e2);
  std::printf("semi-Lagrangian (euler): L1 %.3g -> %.3g, order %.2f\n", e1, e2, order);
  EXPECT_GT(order, 0.6);
  EXPECT_LT(order, 1.5);
}

TEST(Advection, RotationOrderMacCormackAboutTwo) {
  const double e1 = rotation_error(64, AdvectionScheme::MacCormack, Backtrace::Rk2);
  const double e2 = rotation_error(128, AdvectionScheme::MacCormack, Backtrace::Rk2);
  const double order = std::log2(e1 / e2);
  std::printf("MacCormack (rk2): L1 %.3g -> %.3g, order %.2f\n", e1, e2, order);
  EXPECT_GT(order, 1.5);
  EXPECT_LT(e2, rotation_error(128, AdvectionScheme::SemiLagrangian, Backtrace::Euler));
}

TEST(Advection, RotationOrderBfeccAboutTwo) {
  const double e1 = rotation_error(64, AdvectionScheme::Bfecc, Backtrace::Rk2);
  const double e2 = rotation_error(128, AdvectionScheme::Bfecc, Backtrace::Rk2);
  const double order = std::log2(e1 / e2);
  std::printf("BFECC (rk2): L1 %.3g -> %.3g, order %.2f\n", e1, e2, order);
  EXPECT_GT(order, 1.5);
  EXPECT_LT(e2, rotation_error(128, AdvectionScheme::SemiLagrangian, Backtrace::Euler));
}

TEST(Advection, LinearSemiLagrangianCreatesNoNewExtrema) {
  MacGrid<2> g({32, 32}, 1.0 / 32);
  fill_velocity(g, [&](const RVec<2>& x) { return RVec<2>{-(x[1] - 0.5) + 0.3, (x[0] - 0.5)}; });
  double lo = 1e9, hi = -1e9;
  for (std::ptrdiff_t c = 0; c < g.cell_count(); ++c) {
    Rng rng(1, {static_cast<std::uint64_t>(c)});
    const double v = rng.uniform(-2.0, 3.0);
    g.density.data[static_cast<std::size_t>(c)] = v;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  AdvectionParams p;
  Field<2> next;
  for (int s = 0; s < 20; ++s) {
    advect(g, g.density, next, 0.013, p, Interpolation::Linear);
    g.density.data.swap(next.data);
  }
  for (double v : g.density.data) {
    EXPECT_GE(v, lo);
    EXPECT_LE(v, hi);
  }
}

}  // namespace
}  // namespace lumiflow::euler
