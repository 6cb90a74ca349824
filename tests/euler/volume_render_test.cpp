// Volume rendering oracles (view/volume_render.h): a uniform-density box seen
// along an axis and along an oblique ray has transmittance exp(−σρL) for the chord length L;
// the cell-by-cell march equals a fine Riemann sum of the optical depth; an empty grid shows
// the background; a solid face is hit at its distance with its normal and shaded by Lambert;
// 1 and 2 threads give the same bits.
#include <gtest/gtest.h>

#include <cmath>

#include "core/parallel.h"
#include "core/rng.h"
#include "euler/grid/mac_grid.h"
#include "view/volume_render.h"

namespace lumiflow::euler {

using namespace lumiflow::view;  // the renders of solvers/view
namespace {

// 8 × 6 × 5 cells of 0.5: the box [0, 4] × [0, 3] × [0, 2.5].
MacGrid<3> grid(double rho = 0.0) {
  MacGrid<3> g({8, 6, 5}, 0.5);
  std::fill(g.density.data.begin(), g.density.data.end(), rho);
  return g;
}

VolumeRenderParams params() {
  VolumeRenderParams p;
  p.extinction = 1.3;
  p.background = {0.1, 0.2, 0.3};
  p.outline_pixels = 0.0;
  return p;
}

TEST(VolumeRender, UniformBoxAlongAnAxisGivesExpOfMinusSigmaRhoL) {
  const double rho = 0.7;
  const MacGrid<3> g = grid(rho);
  const VolumeRenderParams p = params();
  // Along +x through the box: L = 8 cells · 0.5 = 4.
  const VolumeSample s = march_ray(g, {{-3.0, 1.3, 1.1}, {1.0, 0.0, 0.0}}, p);
  const double T = std::exp(-p.extinction * rho * 4.0);
  EXPECT_NEAR(s.transmittance, T, 1e-14);
  EXPECT_NEAR(s.optical_depth, p.extinction * rho * 4.0, 1e-13);
  EXPECT_EQ(s.cells, 8);
  EXPECT_FALSE(s.hit_solid);
  // Emission = absorption, white smoke: L = (1 − T) · smoke + T · background.
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(s.radiance[c], (1.0 - T) + T * p.background[c], 1e-14);
  // Along −z from above: L = 5 cells · 0.5 = 2.5.
  const VolumeSample down = march_ray(g, {{2.2, 1.7, 9.0}, {0.0, 0.0, -1.0}}, p);
  EXPECT_NEAR(down.transmittance, std::exp(-p.extinction * rho * 2.5), 1e-14);
  EXPECT_EQ(down.cells, 5);
}

TEST(VolumeRender, CameraCentrePixelSeesTheChord) {
  const double rho = 0.4;
  const MacGrid<3> g = grid(rho);
  VolumeRenderParams p = params();
  // An odd image: the centre pixel's ray is the viewing axis, here +y through x = 1.1, z = 0.9.
  p.camera.position = {1.1, -5.0, 0.9};
  p.camera.look_at = {1.1, 1.0, 0.9};
  p.camera.up = {0.0, 0.0, 1.0};
  p.camera.width = 7;
  p.camera.height = 5;
  const Image im = volume_image(g, p);
  const double T = std::exp(-p.extinction * rho * 3.0);  // L = 6 cells · 0.5
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(im.at(3, 2, c), (1.0 - T) + T * p.background[c], 1e-6);  // float pixels
}

TEST(VolumeRender, ObliqueChordAndCameraInside) {
  const double rho = 1.1;
  const MacGrid<3> g = grid(rho);
  const VolumeRenderParams p = params();
  // Enters the face x = 0 at A and leaves the face x = 4 at B: L = |B − A|.
  const Vec3 A{0.0, 0.7, 0.4}, B{4.0, 2.3, 2.1};
  const Vec3 d = normalize(B - A);
  const VolumeSample s = march_ray(g, {A - 2.0 * d, d}, p);
  EXPECT_NEAR(s.optical_depth, p.extinction * rho * length(B - A), 1e-12);
  EXPECT_NEAR(s.transmittance, std::exp(-p.extinction * rho * length(B - A)), 1e-13);
  // From a point inside: only the part from there to B counts.
  const Vec3 M = A + 0.3 * (B - A);
  const VolumeSample in = march_ray(g, {M, d}, p);
  EXPECT_NEAR(in.optical_depth, p.extinction * rho * length(B - M), 1e-12);
  // A ray that misses the box sees the background.
  const VolumeSample miss = march_ray(g, {{-1.0, -1.0, -1.0}, normalize(Vec3{-1.0, 0.2, 0.1})}, p);
  EXPECT_EQ(miss.radiance, p.background);
  EXPECT_EQ(miss.cells, 0);
}

TEST(VolumeRender, CellMarchEqualsAFineRiemannSum) {
  MacGrid<3> g = grid();
  for (std::size_t i = 0; i < g.density.data.size(); ++i) {
    Rng rng(7, {i});
    g.density.data[i] = rng.uniform(0.0, 2.0);
  }
  const VolumeRenderParams p = params();
  for (std::uint64_t k = 0; k < 5; ++k) {
    Rng rng(11, {k});
    const Vec3 o{rng.uniform(-3.0, -1.0), rng.uniform(-2.0, 0.0), rng.uniform(-1.0, 0.0)};
    const Vec3 target{rng.uniform(1.0, 3.0), rng.uniform(1.0, 2.0), rng.uniform(0.5, 2.0)};
    const Vec3 d = normalize(target - o);
    const VolumeSample s = march_ray(g, {o, d}, p);
    // The midpoint rule over [0, 20] with 400,000 steps.
    const int n = 400000;
    const double ds = 20.0 / n;
    double tau = 0.0;
    for (int i = 0; i < n; ++i) {
      const Vec3 x = o + ((i + 0.5) * ds) * d;
      IVec<3> c;
      bool inside = true;
      for (int a = 0; a < 3; ++a) {
        c[a] = static_cast<int>(std::floor(x[a] / g.h));
        inside = inside && x[a] >= 0.0 && c[a] < g.n[a];
      }
      if (inside) tau += p.extinction * g.density(c) * ds;
    }
    // The midpoint rule errs by at most ds · σ · max ρ at each of the ≤ 8 + 6 + 5 + 1 cell
    // boundaries the ray crosses; a missed or doubled cell would cost ~σρh ≈ 0.65.
    EXPECT_GT(tau, 0.5);
    EXPECT_NEAR(s.optical_depth, tau, 20 * ds * p.extinction * 2.0) << "ray " << k;
  }
}

TEST(VolumeRender, EmptyGridShowsTheBackground) {
  const MacGrid<3> g = grid();
  VolumeRenderParams p = params();
  p.camera = default_volume_camera(g.n, g.h);
  p.camera.width = 40;
  p.camera.height = 30;
  const Image im = volume_image(g, p);
  for (int y = 0; y < im.height(); ++y)
    for (int x = 0; x < im.width(); ++x)
      for (int c = 0; c < 3; ++c) ASSERT_EQ(im.at(x, y, c), static_cast<float>(p.background[c])) << x << "," << y;
}

TEST(VolumeRender, SolidFaceIsHitAndLambertShaded) {
  MacGrid<3> g = grid(0.5);
  for (int k = 1; k <= 3; ++k)
    for (int j = 2; j <= 3; ++j)
      for (int i = 4; i <= 5; ++i) g.solid[static_cast<std::size_t>(g.cell_index({i, j, k}))] = 1;
  VolumeRenderParams p = params();
  p.light_direction = {-2.0, 0.0, 0.0};  // straight at the −x face
  const VolumeSample s = march_ray(g, {{-1.0, 1.25, 1.2}, {1.0, 0.0, 0.0}}, p);
  ASSERT_TRUE(s.hit_solid);
  EXPECT_NEAR(s.t_hit, 3.0, 1e-14);  // the face x = 4 · 0.5 = 2
  EXPECT_EQ(s.normal, Vec3(-1.0, 0.0, 0.0));
  EXPECT_EQ(s.cells, 4);
  const double T = std::exp(-p.extinction * 0.5 * 2.0);
  EXPECT_NEAR(s.transmittance, T, 1e-14);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(s.radiance[c], (1.0 - T) + T * p.solid[c], 1e-14);
  // Light parallel to the face: ambient only. Hit from above: the +z face.
  p.light_direction = {0.0, 0.0, 1.0};
  const VolumeSample side = march_ray(g, {{-1.0, 1.25, 1.2}, {1.0, 0.0, 0.0}}, p);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(side.radiance[c], (1.0 - T) + T * p.ambient * p.solid[c], 1e-14);
  const VolumeSample top = march_ray(g, {{2.6, 1.6, 5.0}, {0.0, 0.0, -1.0}}, p);
  ASSERT_TRUE(top.hit_solid);
  EXPECT_EQ(top.normal, Vec3(0.0, 0.0, 1.0));
  EXPECT_NEAR(top.t_hit, 3.0, 1e-14);  // the face z = 4 · 0.5 = 2
}

TEST(VolumeRender, SameBitsForOneAndTwoThreads) {
  MacGrid<3> g = grid();
  for (std::size_t i = 0; i < g.density.data.size(); ++i) {
    Rng rng(3, {i});
    g.density.data[i] = rng.uniform(0.0, 1.0);
  }
  g.solid[static_cast<std::size_t>(g.cell_index({4, 3, 2}))] = 1;
  VolumeRenderParams p;
  p.camera = default_volume_camera(g.n, g.h);
  p.camera.width = 64;
  p.camera.height = 48;
  Image one, two;
  {
    ThreadScope t(1);
    one = volume_image(g, p);
  }
  {
    ThreadScope t(2);
    two = volume_image(g, p);
  }
  EXPECT_EQ(one.values(), two.values());
}

}  // namespace
}  // namespace lumiflow::euler
