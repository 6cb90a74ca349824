// Oracles for the SPH kernels in 2D and 3D:
//  - ∫W dV = 1, by radial Gauss–Legendre quadrature and by a Cartesian midpoint rule;
//  - compact support (W, ∇W, ∇²W vanish at and beyond h) and symmetry ∇W(−r) = −∇W(r);
//  - ∇W and ∇²W equal central finite differences of W;
//  - which 2D viscosity constant is right: 40/(πh⁵) normalises the kernel and makes the
//    SPH Laplacian of a quadratic field exact; the seed's 30/(πh⁵) gives 3/4 of it;
//  - the seed's 3D constants in 2D give a density ~31× too high at h = 0.04 (why it "exploded").
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/rng.h"
#include "sph/kernels/kernel.h"

namespace lumiflow::sph {
namespace {

constexpr KernelKind kAll[] = {KernelKind::Poly6, KernelKind::Spiky, KernelKind::Viscosity, KernelKind::CubicSpline,
                               KernelKind::WendlandC2};

// ∫_0^h f(r) S_d r^{d−1} dr, composite 5-point Gauss–Legendre on 400 panels (panel edges
// include q = 1/2, where the cubic spline changes piece).
template <int Dim, class F>
double radial_integral(F&& f, double h) {
  static const double x[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831, 0.9061798459386640};
  static const double w[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665,
                              0.2369268850561891};
  const int panels = 400;
  const double surface = Dim == 2 ? 2.0 * std::numbers::pi : 4.0 * std::numbers::pi;
  double sum = 0.0;
  for (int k = 0; k < panels; ++k) {
    const double a = h * k / panels, b = h * (k + 1) / panels, c = 0.5 * (a + b), hw = 0.5 * (b - a);
    for (int i = 0; i < 5; ++i) {
      const double r = c + hw * x[i];
      sum += w[i] * hw * f(r) * surface * std::pow(r, Dim - 1);
    }
  }
  return sum;
}

template <int Dim>
void check_normalisation() {
  for (KernelKind k : kAll) {
    for (double h : {0.04, 1.0}) {
      const Kernel<Dim> w(k, h);
      const double integral = radial_integral<Dim>([&](double r) { return w.value(r); }, h);
      // The viscosity kernel's 1/r (3D) and log r (2D) singularities converge more slowly.
      EXPECT_NEAR(integral, 1.0, k == KernelKind::Viscosity ? 2e-5 : 1e-10) << kernel_name(k) << " h=" << h;
    }
  }
}
TEST(Kernels, IntegrateToOneRadially2D) { check_normalisation<2>(); }
TEST(Kernels, IntegrateToOneRadially3D) { check_normalisation<3>(); }

// Independent of the radial formula: a Cartesian midpoint rule over the support box.
TEST(Kernels, IntegrateToOneOnCartesianGrid) {
  const double h = 0.04;
  for (KernelKind k : kAll) {
    const Kernel<2> w2(k, h);
    const int n2 = 600;
    double s2 = 0;
    for (int i = 0; i < n2; ++i)
      for (int j = 0; j < n2; ++j) {
        const double x = -h + (i + 0.5) * 2 * h / n2, y = -h + (j + 0.5) * 2 * h / n2;
        s2 += w2.value(std::sqrt(x * x + y * y));
      }
    s2 *= (2 * h / n2) * (2 * h / n2);
    EXPECT_NEAR(s2, 1.0, 2e-4) << "2D " << kernel_name(k);
    const Kernel<3> w3(k, h);
    const int n3 = 120;
    double s3 = 0;
    for (int i = 0; i < n3; ++i)
      for (int j = 0; j < n3; ++j)
        for (int l = 0; l < n3; ++l) {
          const double x = -h + (i + 0.5) * 2 * h / n3, y = -h + (j + 0.5) * 2 * h / n3, z = -h + (l + 0.5) * 2 * h / n3;
          s3 += w3.value(std::sqrt(x * x + y * y + z * z));
        }
    s3 *= std::pow(2 * h / n3, 3);
    EXPECT_NEAR(s3, 1.0, 2e-3) << "3D " << kernel_name(k);
  }
}

template <int Dim>
void check_support_and_symmetry() {
  const double h = 0.04;
  for (KernelKind k : kAll) {
    const Kernel<Dim> w(k, h);
    for (double r : {h, h * (1 + 1e-12), 1.5 * h, 10 * h}) {
      EXPECT_EQ(w.value(r), 0.0) << kernel_name(k);
      EXPECT_EQ(w.derivative(r), 0.0) << kernel_name(k);
      EXPECT_EQ(w.laplacian(r), 0.0) << kernel_name(k);
    }
    // Continuous at the edge of the support.
    EXPECT_NEAR(w.value(h * (1 - 1e-6)), 0.0, 1e-9 * w.value(0.3 * h)) << kernel_name(k);
    EXPECT_GT(w.value(0.5 * h), 0.0) << kernel_name(k);
    for (std::uint64_t s = 0; s < 50; ++s) {
      Rng rng(11, {s});
      Vec<Dim> r;
      for (int a = 0; a < Dim; ++a) r[a] = rng.uniform(-h, h) / std::sqrt(double(Dim));
      const double len = length(r);
      const Vec<Dim> g1 = w.gradient(r, len), g2 = w.gradient(-r, length(-r));
      for (int a = 0; a < Dim; ++a) EXPECT_EQ(g1[a], -g2[a]) << kernel_name(k);
      // The gradient points inward (W decreases with r) for every kernel here except the
      // viscosity kernel, which is also decreasing: dW/dr ≤ 0 on (0, h).
      EXPECT_LE(w.derivative(len), 0.0) << kernel_name(k);
    }
    EXPECT_EQ(length(w.gradient(Vec<Dim>{}, 0.0)), 0.0);
  }
}
TEST(Kernels, CompactSupportAndSymmetry2D) { check_support_and_symmetry<2>(); }
TEST(Kernels, CompactSupportAndSymmetry3D) { check_support_and_symmetry<3>(); }

template <int Dim>
void check_finite_differences() {
  const double h = 0.04;
  for (KernelKind k : kAll) {
    const Kernel<Dim> w(k, h);
    auto W = [&](const Vec<Dim>& x) { return w.value(length(x)); };
    for (std::uint64_t s = 0; s < 40; ++s) {
      Rng rng(12, {s});
      Vec<Dim> dir;
      for (int a = 0; a < Dim; ++a) dir[a] = rng.uniform(-1, 1);
      double q = rng.uniform(0.1, 0.95);
      if (std::abs(q - 0.5) < 0.01) q += 0.02;  // away from the cubic spline's joint
      const Vec<Dim> x = normalize(dir) * (q * h);
      const double r = length(x);
      const double d1 = 1e-6 * h, d2 = 1e-4 * h;
      const Vec<Dim> g = w.gradient(x, r);
      double lap_fd = 0;
      for (int a = 0; a < Dim; ++a) {
        Vec<Dim> e{};
        e[a] = 1.0;
        const double gfd = (W(x + e * d1) - W(x - e * d1)) / (2 * d1);
        EXPECT_NEAR(g[a], gfd, 1e-6 * std::abs(w.derivative(r)) + 1e-9 * w.value(0.0) / h)
            << kernel_name(k) << " q=" << q;
        lap_fd += (W(x + e * d2) - 2 * W(x) + W(x - e * d2)) / (d2 * d2);
      }
      const double lap = w.laplacian(r);
      EXPECT_NEAR(lap, lap_fd, 1e-4 * std::abs(lap) + 1e-6 * w.value(0.0) / (h * h)) << kernel_name(k) << " q=" << q;
    }
  }
}
TEST(Kernels, DerivativesEqualFiniteDifferences2D) { check_finite_differences<2>(); }
TEST(Kernels, DerivativesEqualFiniteDifferences3D) { check_finite_differences<3>(); }

// The seed's published constants: its 2D poly6 (18) and 2D poly6 gradient (21), and the
// 3D poly6 (23), spiky gradient (24), viscosity Laplacian (25), poly6 gradient (26) equal
// the normalised ones; only its 2D viscosity Laplacian differs.
TEST(Kernels, SeedConstantsAgainstTheReport) {
  const double h = 0.04, pi = std::numbers::pi, r = 0.013;
  const Kernel<2> p6(KernelKind::Poly6, h, KernelConstants::Laplacian30);
  EXPECT_DOUBLE_EQ(p6.value(r), 4 / (pi * std::pow(h, 8)) * std::pow(h * h - r * r, 3));                  // (18)
  EXPECT_DOUBLE_EQ(p6.derivative(r), -24 * r / (pi * std::pow(h, 8)) * std::pow(h * h - r * r, 2));       // (21)
  const Kernel<2> v2s(KernelKind::Viscosity, h, KernelConstants::Laplacian30);
  EXPECT_DOUBLE_EQ(v2s.laplacian(r), 30 / (pi * std::pow(h, 5)) * (h - r));                              // seed §三(三)6
  EXPECT_DOUBLE_EQ(Kernel<2>(KernelKind::Viscosity, h).laplacian(r), 40 / (pi * std::pow(h, 5)) * (h - r));
  const Kernel<3> p3(KernelKind::Poly6, h, KernelConstants::Laplacian30);
  EXPECT_DOUBLE_EQ(p3.value(r), 315 / (64 * pi * h * h * h) * std::pow(1 - r * r / (h * h), 3));         // (23)
  EXPECT_DOUBLE_EQ(p3.derivative(r), -945 * r / (32 * pi * std::pow(h, 5)) * std::pow(1 - r * r / (h * h), 2));  // (26)
  EXPECT_DOUBLE_EQ(Kernel<3>(KernelKind::Spiky, h, KernelConstants::Laplacian30).derivative(r),
                   -45 / (pi * std::pow(h, 4)) * std::pow(1 - r / h, 2));                                  // (24)
  EXPECT_DOUBLE_EQ(Kernel<3>(KernelKind::Viscosity, h, KernelConstants::Laplacian30).laplacian(r),
                   45 / (pi * std::pow(h, 6)) * (h - r));                                                  // (25)
}

// Which 2D viscosity constant is right. Three independent checks:
//  (a) the kernel whose Laplacian is K(h − r) integrates to K π h⁵/40: 1 for K = 40/(πh⁵),
//      3/4 for the seed's 30/(πh⁵);
//  (b) for any normalised kernel with W(h) = W'(h) = 0, ∫ r² ∇²W dV = 2d (integration by parts),
//      which is what makes the SPH viscosity term Σ V (v_j − v_i) ∇²W converge to ∇²v:
//      40 gives 4 in 2D, 30 gives 3;
//  (c) on a fine lattice, Σ_j V (v_j − v_i) ∇²W_ij of v = x² + y² (∇²v = 4) reproduces 4 with
//      40/(πh⁵) and 3 with 30/(πh⁵).
TEST(Kernels, TwoDViscosityLaplacianConstantIsFortyNotThirty) {
  const double h = 0.04;
  const Kernel<2> exact(KernelKind::Viscosity, h), seed(KernelKind::Viscosity, h, KernelConstants::Laplacian30);
  EXPECT_NEAR(radial_integral<2>([&](double r) { return exact.value(r); }, h), 1.0, 2e-5);       // (a)
  EXPECT_NEAR(radial_integral<2>([&](double r) { return seed.value(r); }, h), 0.75, 2e-5);
  auto moment = [&](const Kernel<2>& w) { return radial_integral<2>([&](double r) { return r * r * w.laplacian(r); }, h); };
  EXPECT_NEAR(moment(exact), 4.0, 1e-9);                                                          // (b)
  EXPECT_NEAR(moment(seed), 3.0, 1e-9);
  for (KernelKind k : kAll) EXPECT_NEAR(moment(Kernel<2>(k, h)), 4.0, 1e-6) << kernel_name(k);
  const Kernel<3> e3(KernelKind::Viscosity, h);
  EXPECT_NEAR(radial_integral<3>([&](double r) { return r * r * e3.laplacian(r); }, h), 6.0, 1e-9);
  // (c) lattice Laplacian at the origin, spacing h/20.
  const double dx = h / 20, V = dx * dx;
  auto lattice_laplacian = [&](const Kernel<2>& w) {
    double s = 0;
    for (int i = -25; i <= 25; ++i)
      for (int j = -25; j <= 25; ++j) {
        if (i == 0 && j == 0) continue;
        const double x = i * dx, y = j * dx;
        s += V * (x * x + y * y) * w.laplacian(std::sqrt(x * x + y * y));
      }
    return s;
  };
  EXPECT_NEAR(lattice_laplacian(exact), 4.0, 0.04);
  EXPECT_NEAR(lattice_laplacian(seed), 3.0, 0.03);
}

TEST(Kernels, ThreeDConstantsInTwoDOverestimateDensity) {
  const double h = 0.04;
  const Kernel<2> right(KernelKind::Poly6, h), wrong(KernelKind::Poly6, h, KernelConstants::ThreeDInTwoD);
  const double ratio = wrong.value(0.0) / right.value(0.0);
  EXPECT_NEAR(ratio, 315.0 / (64.0 * 4.0 * h), 1e-9);  // = 30.8 at h = 0.04
  EXPECT_GT(ratio, 30.0);
  EXPECT_NEAR(radial_integral<2>([&](double r) { return wrong.value(r); }, h), ratio, 1e-8);
}

}  // namespace
}  // namespace lumiflow::sph
