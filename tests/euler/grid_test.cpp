// MAC grid oracles: divergence (seed eq. (8)) exact for linear fields and second order for
// smooth ones; interpolation exact for linear fields, the cubic third order with the period-2
// gain of linear interpolation; the period-2 (Nyquist) energy measure; grid bookkeeping.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>

#include "core/rng.h"
#include "euler/grid/cubic4.h"
#include "euler/grid/loops.h"
#include "euler/grid/mac_grid.h"
#include "euler/grid/nyquist.h"

namespace lumiflow::euler {
namespace {

template <int Dim, class F>
void fill_faces(MacGrid<Dim>& g, F&& f) {
  for (int a = 0; a < Dim; ++a)
    for (std::ptrdiff_t id = 0; id < g.vel[a].count(); ++id)
      g.vel[a].data[static_cast<std::size_t>(id)] = f(a, g.face_center(a, g.vel[a].coord(id)));
}

TEST(MacGrid, DivergenceExactForLinearField2D) {
  MacGrid<2> g({7, 5}, 0.3);
  // u = (2x - y + 1, 3x + 0.5y): ∇·u = 2.5
  fill_faces(g, [](int a, const RVec<2>& x) { return a == 0 ? 2 * x[0] - x[1] + 1 : 3 * x[0] + 0.5 * x[1]; });
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < 7; ++i) EXPECT_NEAR(g.divergence(IVec<2>{i, j}), 2.5, 1e-12);
}

TEST(MacGrid, DivergenceExactForLinearField3D) {
  MacGrid<3> g({4, 5, 6}, 0.25);
  fill_faces(g, [](int a, const RVec<3>& x) { return (a + 1.0) * x[a] + x[(a + 1) % 3]; });  // ∇·u = 1+2+3
  for (std::ptrdiff_t c = 0; c < g.cell_count(); ++c) EXPECT_NEAR(g.divergence(c), 6.0, 1e-12);
}

// Smooth field u = (sin x cos y, sin y cos x)/..., ∇·u = 2 cos x cos y: error O(h²).
double divergence_error(int n) {
  const double L = 2.0, h = L / n;
  MacGrid<2> g({n, n}, h);
  fill_faces(g, [](int a, const RVec<2>& x) {
    return a == 0 ? std::sin(x[0]) * std::cos(x[1]) : std::sin(x[1]) * std::cos(x[0]);
  });
  double e = 0;
  for (std::ptrdiff_t c = 0; c < g.cell_count(); ++c) {
    const RVec<2> x = g.cell_center(g.density.coord(c));
    e = std::max(e, std::abs(g.divergence(c) - 2 * std::cos(x[0]) * std::cos(x[1])));
  }
  return e;
}

TEST(MacGrid, DivergenceSecondOrderForSmoothField) {
  const double e1 = divergence_error(16), e2 = divergence_error(32), e3 = divergence_error(64);
  EXPECT_NEAR(std::log2(e1 / e2), 2.0, 0.1);
  EXPECT_NEAR(std::log2(e2 / e3), 2.0, 0.1);
}

TEST(Interpolation, LinearAndCubicExactForLinearFieldInside) {
  MacGrid<3> g({6, 7, 8}, 0.5);
  auto f = [](const RVec<3>& x) { return 1.0 + 2 * x[0] - 0.5 * x[1] + 0.25 * x[2]; };
  for (std::ptrdiff_t c = 0; c < g.cell_count(); ++c) g.density.data[static_cast<std::size_t>(c)] = f(g.cell_center(g.density.coord(c)));
  for (double s : {0.3, 0.77, 0.95}) {
    const RVec<3> x{1.0 + s, 1.2 + s, 1.4 + s};
    EXPECT_NEAR(sample_linear(g.density, x, 2.0), f(x), 1e-12);
    EXPECT_NEAR(sample_cubic(g.density, x, 2.0), f(x), 1e-12);
  }
}

TEST(Interpolation, CubicIsMonotoneOnMonotoneData) {
  // Sign-clamped Hermite tangents: no overshoot for a step.
  for (double t = 0; t <= 1.0; t += 0.05) {
    const double v = monotone_cubic_1d(0, 0, 1, 1, t);
    EXPECT_GE(v, 0.0);
    EXPECT_LE(v, 1.0);
  }
  EXPECT_DOUBLE_EQ(monotone_cubic_1d(3, 5, 5, 7, 0.4), 5.0);  // flat interval stays flat
}

// The framework's cubic (the branch-free tangent clamp) gives the same bits as the framework's
// branches, on data with many equal neighbours (Δq = 0) and both signs.
TEST(Interpolation, BranchFreeCubicEqualsTheBranchyClamp) {
  auto branchy = [](double q1, double q2, double q3, double q4, double t) {
    const double dq = q3 - q2;
    double d1 = 0.5 * (q3 - q1), d2 = 0.5 * (q4 - q2);
    if (dq > 0) { d1 = std::max(d1, 0.0); d2 = std::max(d2, 0.0); }
    else if (dq < 0) { d1 = std::min(d1, 0.0); d2 = std::min(d2, 0.0); }
    else { d1 = d2 = 0.0; }
    const double a3 = d1 + d2 - 2.0 * dq, a2 = 3.0 * dq - 2.0 * d1 - d2;
    return ((a3 * t + a2) * t + d1) * t + q2;
  };
  const double values[] = {0.0, 1.0, -1.0, 0.5, 2.0, 1e-300, -3.25};
  int checked = 0;
  for (double q1 : values)
    for (double q2 : values)
      for (double q3 : values)
        for (double q4 : values)
          for (double t : {0.0, 0.3, 0.5, 0.999}) {
            const double a = framework_cubic_1d(q1, q2, q3, q4, t), b = branchy(q1, q2, q3, q4, t);
            ASSERT_EQ(std::bit_cast<std::uint64_t>(a + 0.0), std::bit_cast<std::uint64_t>(b + 0.0))
                << q1 << " " << q2 << " " << q3 << " " << q4 << " " << t;
            ++checked;
          }
  EXPECT_EQ(checked, 7 * 7 * 7 * 7 * 4);
}

// The period-2 mode q_k = (−1)^k keeps the share 1 − 2t of linear interpolation, alone (a
// zig-zag stencil) and on a trend (the corrected cubic); the framework's cubic keeps
// 1 − 6t² + 4t³ (alone and on monotone data), more than linear for every t in (0, ½): the
// mode the stripes live on.
TEST(Interpolation, CubicDampsThePeriodTwoModeAsLinearDoes) {
  for (double t : {0.05, 0.1, 0.25, 0.4, 0.6, 0.9}) {
    const double linear_gain = 1 - 2 * t, framework_gain = 1 - 6 * t * t + 4 * t * t * t;
    for (double trend : {0.0, 0.05, 1.0}) {  // 0.05: still a zig-zag; 1.0: monotone data
      const double a = 0.1, c = 0.3;
      auto q = [&](int k) { return c + trend * k + a * (k % 2 == 0 ? 1.0 : -1.0); };
      for (int k = 4; k < 6; ++k) {  // q2 = q(k): an even and an odd interval
        const double sign = k % 2 == 0 ? 1.0 : -1.0, smooth = c + trend * (k + t);
        const double gain = (monotone_cubic_1d(q(k - 1), q(k), q(k + 1), q(k + 2), t) - smooth) / (sign * a);
        EXPECT_NEAR(gain, linear_gain, 1e-12) << "t " << t << " trend " << trend << " k " << k;
        const double old_gain = (framework_cubic_1d(q(k - 1), q(k), q(k + 1), q(k + 2), t) - smooth) / (sign * a);
        if (trend != 0.05) {  // (on the trended zig-zag its clamp acts on one tangent only)
          EXPECT_NEAR(old_gain, framework_gain, 1e-12) << "t " << t << " trend " << trend << " k " << k;
        }
        if (t < 0.5) {
          EXPECT_GT(old_gain, linear_gain);
        }
      }
    }
  }
}

// Max interpolation error of sin(2πx) sampled n times per period, at fractions 0.05 … 0.95.
template <class Interp>
double sine_interpolation_error(int n, Interp&& interp) {
  auto q = [&](int k) { return std::sin(2 * std::numbers::pi * k / n); };
  double e = 0.0;
  for (int k = 0; k < n; ++k)
    for (int s = 1; s < 20; ++s) {
      const double t = s / 20.0;
      e = std::max(e, std::abs(interp(q(k - 1), q(k), q(k + 1), q(k + 2), t) - std::sin(2 * std::numbers::pi * (k + t) / n)));
    }
  return e;
}

// The period-2 correction leaves the cubic third order and exact on quadratic data, and its
// error on a resolved sine is smaller than the framework's (about half of it from 32 samples
// per period).
TEST(Interpolation, CubicIsThirdOrderAndNoLessAccurateThanTheFramework) {
  double previous = 0.0;
  for (int n : {16, 32, 64, 128}) {
    const double e = sine_interpolation_error(n, monotone_cubic_1d);
    const double framework = sine_interpolation_error(n, framework_cubic_1d);
    std::printf("n %d: max error %.3e (framework %.3e)\n", n, e, framework);
    EXPECT_LE(e, (n == 16 ? 0.7 : 0.6) * framework);
    if (previous > 0 && n > 32) {
      EXPECT_NEAR(std::log2(previous / e), 3.0, 0.25) << n;
    }
    previous = e;
  }
  auto quadratic = [](double x) { return 0.5 + 0.25 * x + 0.125 * x * x; };
  for (double t : {0.1, 0.35, 0.8})
    EXPECT_NEAR(monotone_cubic_1d(quadratic(1), quadratic(2), quadratic(3), quadratic(4), t), quadratic(2 + t), 1e-12);
}

// The Nyquist share of a field (nyquist.h): 1 for a period-2 field whatever its amplitude per
// line, its exact share for a constant plus a period-2 part, 0 for a constant, next to 0 for
// smooth fields, on cell-centred and face fields, in 2D and 3D.
TEST(NyquistFraction, PeriodTwoFieldIsOne) {
  Field<2> f({20, 9}, RVec<2>(0.5));
  for (int j = 0; j < 9; ++j)
    for (int i = 0; i < 20; ++i) f({i, j}) = (1.0 + j) * (i % 2 == 0 ? 1.0 : -1.0);
  EXPECT_NEAR(nyquist_fraction_x(f, {0, 0}, {20, 9}), 1.0, 1e-12);
  EXPECT_NEAR(nyquist_fraction_x(f, {3, 2}, {17, 7}), 1.0, 1e-12);  // a box starting on an odd column
  Field<3> g({13, 4, 5}, RVec<3>{0.0, 0.5, 0.5});  // x faces of a 12 × 4 × 5 grid
  for (std::ptrdiff_t id = 0; id < g.count(); ++id) g.data[static_cast<std::size_t>(id)] = g.coord(id)[0] % 2 ? -2.5 : 2.5;
  EXPECT_NEAR(nyquist_fraction_x(g, {0, 0, 0}, {13, 4, 5}), 1.0, 1e-12);
}

TEST(NyquistFraction, ConstantPlusPeriodTwoGivesItsShare) {
  const double eps = 0.05;
  Field<2> f({24, 6}, RVec<2>(0.5));
  for (std::ptrdiff_t id = 0; id < f.count(); ++id) f.data[static_cast<std::size_t>(id)] = 1.0 + (f.coord(id)[0] % 2 ? -eps : eps);
  EXPECT_NEAR(nyquist_fraction_x(f, {2, 0}, {22, 6}), eps * eps / (1 + eps * eps), 1e-14);
  for (double& v : f.data) v = 3.0;
  EXPECT_LT(nyquist_fraction_x(f, {2, 0}, {22, 6}), 1e-28);
  EXPECT_EQ(nyquist_fraction_x(Field<2>({24, 6}, RVec<2>(0.5)), {0, 0}, {24, 6}), 0.0);  // all zero
  EXPECT_EQ(nyquist_fraction_x(f, {5, 0}, {5, 6}), 0.0);                                  // an empty box
}

TEST(NyquistFraction, SmoothFieldsAreNearZero) {
  Field<2> f({26, 8}, RVec<2>(0.5));
  Field<3> g({26, 5, 6}, RVec<3>(0.5));
  double worst = 0.0;
  for (double k : {0.2, 0.6, 1.0}) {  // wavelengths 31, 10 and 6 cells; plus a ramp and an offset
    for (std::ptrdiff_t id = 0; id < f.count(); ++id) {
      const IVec<2> c = f.coord(id);
      f.data[static_cast<std::size_t>(id)] = 2.0 + 0.1 * c[0] + std::sin(k * c[0] + 0.3 * c[1]);
    }
    for (std::ptrdiff_t id = 0; id < g.count(); ++id) {
      const IVec<3> c = g.coord(id);
      g.data[static_cast<std::size_t>(id)] = std::cos(k * c[0] - 0.2 * c[2]) + 0.05 * c[1];
    }
    worst = std::max({worst, nyquist_fraction_x(f, {0, 0}, {26, 8}), nyquist_fraction_x(g, {0, 0, 0}, {26, 5, 6})});
  }
  std::printf("largest Nyquist share of the smooth fields: %.3g\n", worst);
  EXPECT_LT(worst, 1e-6);
}

// The row sampler of the Euler back-trace gives sample_linear's bits, on staggered layouts,
// at positions inside, on and beyond the lattice, including NaN, and on rows that lie on the
// lattice along y, z or both (where it leaves those axes out; the data has no zeros, so no
// sign of zero can differ).
// Four positions as one register per axis.
template <int Dim>
void lanes_of(const RVec<Dim> (&x)[4], Double4 (&out)[Dim]) {
  for (int a = 0; a < Dim; ++a) out[a] = Double4{x[0][a], x[1][a], x[2][a], x[3][a]};
}

// The four-lane sample_linear4 (linear4.h) gives sample_linear's bits in every lane, in 2D
// and 3D, on staggered layouts, at positions inside, on and beyond the lattice and at NaN.
template <int Dim>
void check_sample_linear4() {
  Rng rng(11, {static_cast<std::uint64_t>(Dim)});
  for (int axis = 0; axis < Dim; ++axis) {
    RVec<Dim> off(0.5);
    off[axis] = 0.0;
    IVec<Dim> n(5);
    n[0] = 7;
    n[axis] += 1;
    Field<Dim> f(n, off);
    for (double& v : f.data) v = rng.uniform() - 0.4;
    const double h = 0.3, inv_h = 1.0 / h;
    for (int trial = 0; trial < 500; ++trial) {
      RVec<Dim> x[4];
      for (int k = 0; k < 4; ++k)
        for (int a = 0; a < Dim; ++a) {
          const double u = rng.uniform();
          x[k][a] = u < 0.05 ? std::nan("") : u < 0.15 ? std::round(u * 40.0) * 0.5 * h : (1.3 * u - 0.15) * n[a] * h;
        }
      Double4 x4[Dim];
      lanes_of(x, x4);
      const Double4 v = sample_linear4<Dim>(f, f.data.data(), x4, inv_h);
      for (int k = 0; k < 4; ++k)
        ASSERT_EQ(std::bit_cast<std::uint64_t>(v[k]), std::bit_cast<std::uint64_t>(sample_linear(f, x[k], inv_h)))
            << "axis " << axis << " trial " << trial << " lane " << k;
    }
  }
}

TEST(Interpolation, FourLaneLinearEqualsSampleLinear2D) { check_sample_linear4<2>(); }
TEST(Interpolation, FourLaneLinearEqualsSampleLinear3D) { check_sample_linear4<3>(); }

// The four-lane cubics (cubic4.h) give sample_cubic's and sample_framework_cubic's bits in
// every lane, on data
// with repeated values, both zeros and infinities, at positions inside, at the edges of and
// beyond the lattice. Where the data holds NaN a lane only has to give a NaN too (which
// operand's payload survives may differ; the solver stops at any non-finite value).
template <int Dim>
void check_sample_cubic4() {
  Rng rng(13, {static_cast<std::uint64_t>(Dim)});
  IVec<Dim> n(6);
  n[0] = 9;
  Field<Dim> f(n, RVec<Dim>(0.5));
  const double specials[] = {0.0, -0.0, 1.0, 1.0, 2.5, -1.0, std::numeric_limits<double>::infinity(), std::nan("")};
  int nan_lanes = 0, runs = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const int kind = trial % 4;  // 0: smooth-ish random, 1: sparse (smoke-like), 2: specials, 3: no NaN specials
    for (double& v : f.data) {
      const double u = rng.uniform();
      v = kind == 0 ? u - 0.3 : kind == 1 ? (u < 0.7 ? 0.0 : u) : specials[std::min(kind == 2 ? 7 : 6, static_cast<int>(8 * u))];
    }
    RVec<Dim> x[4];
    for (int k = 0; k < 4; ++k)
      for (int a = 0; a < Dim; ++a) x[k][a] = (1.3 * rng.uniform() - 0.15) * n[a];  // h = 1
    Double4 x4[Dim];
    lanes_of(x, x4);
    const CubicStencil4<Dim> st(f, x4, 1.0);
    runs += st.x_runs;  // all four lanes away from the x edges: rows loaded as runs
    const Double4 v = interpolate4(st, f.data.data());
    const Double4 w = interpolate4<Dim, framework_cubic4>(st, f.data.data());
    for (int k = 0; k < 4; ++k) {
      const double ref = sample_cubic(f, x[k], 1.0), framework = sample_framework_cubic(f, x[k], 1.0);
      if (std::isnan(ref)) {
        ASSERT_TRUE(std::isnan(v[k])) << "trial " << trial << " lane " << k;
        ++nan_lanes;
      } else {
        ASSERT_EQ(std::bit_cast<std::uint64_t>(v[k]), std::bit_cast<std::uint64_t>(ref)) << "trial " << trial << " lane " << k;
      }
      if (std::isnan(framework)) {
        ASSERT_TRUE(std::isnan(w[k])) << "framework, trial " << trial << " lane " << k;
      } else {
        ASSERT_EQ(std::bit_cast<std::uint64_t>(w[k]), std::bit_cast<std::uint64_t>(framework))
            << "framework, trial " << trial << " lane " << k;
      }
    }
  }
  EXPECT_GT(nan_lanes, 10);
  EXPECT_GT(runs, 100);
  EXPECT_LT(runs, 1900);  // and the one-by-one path at the edges
}

TEST(Interpolation, FourLaneCubicEqualsSampleCubic2D) { check_sample_cubic4<2>(); }
TEST(Interpolation, FourLaneCubicEqualsSampleCubic3D) { check_sample_cubic4<3>(); }

TEST(Interpolation, RowSamplerEqualsSampleLinear) {
  const double h = 0.5, inv_h = 1.0 / h;
  int checked = 0, on_lattice = 0;
  for (const RVec<3>& off : {RVec<3>{0.0, 0.5, 0.5}, RVec<3>{0.5, 0.0, 0.5}, RVec<3>{0.5, 0.5, 0.5}}) {
    Field<3> f({7, 5, 6}, off);
    for (std::size_t i = 0; i < f.data.size(); ++i) f.data[i] = std::sin(1.7 * double(i)) + 0.01 * double(i) + 3.0;
    for (double y : {-0.3, 0.0, 0.41, 1.0, 1.25, 1.9, 2.5}) {
      for (double z : {-1.0, 0.2, 0.75, 1.11, 1.5, 2.3, 9.0}) {
        on_lattice += (y * inv_h - off[1]) == std::floor(y * inv_h - off[1]) ||
                      (z * inv_h - off[2]) == std::floor(z * inv_h - off[2]);
        const RowLinearSampler<3> row(f, RVec<3>{123.0, y, z}, inv_h);
        const double xs[] = {-0.5, 0.0, 0.185, 0.37, 1.0, 2.22, 2.59, 7.0, std::nan("")};
        for (double x : xs) {
          const double a = row.at(x, inv_h), b = sample_linear(f, RVec<3>{x, y, z}, inv_h);
          ASSERT_EQ(std::bit_cast<std::uint64_t>(a), std::bit_cast<std::uint64_t>(b)) << x << " " << y << " " << z;
          ++checked;
        }
        // The four-lane version, on windows of four of the same positions.
        for (int w = 0; w + 4 <= 9; ++w) {
          const Double4 x4{xs[w], xs[w + 1], xs[w + 2], xs[w + 3]};
          const Double4 v = row.at4(x4, inv_h);
          for (int k = 0; k < 4; ++k)
            ASSERT_EQ(std::bit_cast<std::uint64_t>(v[k]), std::bit_cast<std::uint64_t>(row.at(xs[w + k], inv_h)))
                << xs[w + k] << " " << y << " " << z;
        }
      }
    }
  }
  EXPECT_EQ(checked, 3 * 7 * 7 * 9);
  EXPECT_GT(on_lattice, 20);
}

TEST(MacGrid, BoundaryFacesAndWalls) {
  MacGrid<2> g({4, 4}, 1.0);
  g.solid[static_cast<std::size_t>(g.cell_index({1, 1}))] = 1;
  EXPECT_TRUE(g.boundary_face(0, {0, 2}));
  EXPECT_TRUE(g.boundary_face(0, {4, 2}));
  EXPECT_TRUE(g.boundary_face(0, {1, 1}));
  EXPECT_TRUE(g.boundary_face(0, {2, 1}));
  EXPECT_TRUE(g.boundary_face(1, {1, 2}));
  EXPECT_FALSE(g.boundary_face(0, {2, 2}));
  EXPECT_TRUE(g.solid_cell({-1, 0}));
  EXPECT_TRUE(g.has_solids());
  EXPECT_THROW(MacGrid<2>({0, 4}, 1.0), std::invalid_argument);
}

// blocked_sum's association, written out: blocks of kReductionBlock in order, inside a block
// index i into partial sum i mod 8, the partial sums added pairwise. The same bits with one
// and two threads, for lengths below and above the parallel threshold and with a ragged tail.
TEST(Loops, BlockedSumHasItsDocumentedAssociation) {
  for (const std::ptrdiff_t n : {std::ptrdiff_t{5}, std::ptrdiff_t{4099}, std::ptrdiff_t{20011}}) {
    auto f = [](std::ptrdiff_t i) { return 1.0 / double(i + 1) - (i % 3 == 0 ? 0.3 : 0.0); };
    double expected = 0.0;
    for (std::ptrdiff_t b = 0; b < n; b += kReductionBlock) {
      double s[kSumLanes] = {};
      for (std::ptrdiff_t i = b; i < std::min(n, b + kReductionBlock); ++i) s[(i - b) % kSumLanes] += f(i);
      const double block = ((s[0] + s[1]) + (s[2] + s[3])) + ((s[4] + s[5]) + (s[6] + s[7]));
      expected += block;
    }
    for (const int threads : {1, 2}) {
      ThreadScope scope(threads);
      EXPECT_EQ(std::bit_cast<std::uint64_t>(blocked_sum(n, f)), std::bit_cast<std::uint64_t>(expected))
          << "n " << n << ", threads " << threads;
    }
  }
}

// blocked_max is the plain maximum (NaN ignored) for 1 and 2 threads.
TEST(Loops, BlockedMaxIsTheMaximumIgnoringNaN) {
  for (const std::ptrdiff_t n : {std::ptrdiff_t{5}, std::ptrdiff_t{4099}, std::ptrdiff_t{20011}}) {
    auto f = [](std::ptrdiff_t i) {
      return i % 97 == 5 ? std::numeric_limits<double>::quiet_NaN() : std::abs(std::sin(0.37 * double(i)));
    };
    double expected = 0.0;
    for (std::ptrdiff_t i = 0; i < n; ++i) expected = std::max(expected, f(i));
    for (const int threads : {1, 2}) {
      ThreadScope scope(threads);
      EXPECT_EQ(blocked_max(n, f, 0.0), expected) << "n " << n << ", threads " << threads;
    }
  }
}

}  // namespace
}  // namespace lumiflow::euler
