// The particle splatter (view/particle_render.h): a sphere on the viewing axis
// covers exactly the pixels whose centres lie in its projected disc (radius tan(asin(R/D)) on
// the image plane); it is brightest where its normal faces the light and ambient-dark where it
// faces away; the nearer of two overlapping spheres wins in either order, at its exact depth;
// spheres behind the camera are skipped; the container shows its floor; 1 and 2 threads give
// the same bits.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/parallel.h"
#include "core/rng.h"
#include "view/particle_render.h"

namespace lumiflow::sph {

using namespace lumiflow::view;  // the renders of solvers/view
namespace {

view::CameraDesc axis_camera(int size = 101) {
  view::CameraDesc c;
  c.position = {0.0, 0.0, 5.0};
  c.look_at = {0.0, 0.0, 0.0};
  c.up = {0.0, 1.0, 0.0};
  c.fov_deg = 40.0;
  c.width = c.height = size;
  return c;
}

SplatShading no_container() {
  SplatShading s;
  s.container = false;
  return s;
}

TEST(ParticleRender, SphereOnTheAxisCoversItsProjectedDisc) {
  const view::CameraDesc cam = axis_camera();
  const double R = 0.25, D = 5.0;
  const SplatImage im = splat_spheres({{Vec3(0.0), R, Vec3{0.2, 0.4, 0.9}}}, cam, no_container());
  // Image-plane radius of the silhouette, and the plane coordinates of a pixel centre.
  const double rho = std::tan(std::asin(R / D));
  const double half = std::tan(20.0 * std::numbers::pi / 180.0);
  EXPECT_NEAR(rho / (2.0 * half) * cam.height, 6.95, 0.01);  // the disc's radius in pixels
  int covered = 0;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const double a = ((x + 0.5) / cam.width - 0.5) * 2.0 * half;
      const double b = ((cam.height - 1 - y + 0.5) / cam.height - 0.5) * 2.0 * half;
      const double r = std::sqrt(a * a + b * b);
      const int id = im.particle[static_cast<std::size_t>(y * cam.width + x)];
      if (std::abs(r - rho) < 1e-9) continue;  // on the silhouette: either way
      EXPECT_EQ(id, r < rho ? 0 : -1) << x << "," << y;
      covered += id == 0;
      if (id < 0) {
        for (int c = 0; c < 3; ++c) EXPECT_EQ(im.image.at(x, y, c), 1.0f);  // white background
      }
    }
  EXPECT_NEAR(covered, std::numbers::pi * std::pow(rho / (2.0 * half) * cam.height, 2), 12.0);
  // The centre pixel: depth D − R.
  EXPECT_NEAR(im.depth[static_cast<std::size_t>(50 * cam.width + 50)], D - R, 1e-12);
}

TEST(ParticleRender, BrightestWhereTheNormalFacesTheLight) {
  const view::CameraDesc cam = axis_camera();
  const double R = 0.25;
  const Vec3 colour{0.2, 0.4, 0.9};
  SplatShading sh = no_container();
  sh.light_direction = {1.0, 1.0, 1.0};
  const SplatImage im = splat_spheres({{Vec3(0.0), R, colour}}, cam, sh);
  int bx = -1, by = -1;
  float best = -1.0f, darkest = 2.0f;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      if (im.particle[static_cast<std::size_t>(y * cam.width + x)] != 0) continue;
      const float v = im.image.at(x, y, 2);
      if (v > best) { best = v; bx = x; by = y; }
      darkest = std::min(darkest, v);
    }
  // Where n = l: the projection of R · l.
  const view::Camera::Projection pr = view::Camera(cam).project(R * normalize(sh.light_direction));
  const double px = pr.s * cam.width - 0.5, py = cam.height - 0.5 - pr.t * cam.height;
  EXPECT_LE(std::hypot(bx - px, by - py), 1.5);
  EXPECT_NEAR(best, colour[2], 1e-2 * colour[2]);     // ambient + (1 − ambient) n·l, n·l ≈ 1 there
  EXPECT_NEAR(darkest, sh.ambient * colour[2], 1e-6);  // normals facing away: ambient only
  EXPECT_GT(bx, 50);                                                // the light is up and right
  EXPECT_LT(by, 50);
}

TEST(ParticleRender, NearerSphereWinsInEitherOrder) {
  const view::CameraDesc cam = axis_camera();
  const SplatSphere near{{0.05, 0.0, 1.0}, 0.2, {1.0, 0.0, 0.0}};
  const SplatSphere far{{-0.05, 0.0, -1.0}, 0.4, {0.0, 0.0, 1.0}};
  const std::size_t centre = static_cast<std::size_t>(50 * cam.width + 50);
  for (bool near_first : {true, false}) {
    const std::vector<SplatSphere> s = near_first ? std::vector<SplatSphere>{near, far} : std::vector<SplatSphere>{far, near};
    const int near_id = near_first ? 0 : 1, far_id = 1 - near_id;
    const SplatImage im = splat_spheres(s, cam, no_container());
    EXPECT_EQ(im.particle[centre], near_id);
    // The ray of the centre pixel is the axis: it meets the near sphere at z = √(0.2² − 0.05²) + 1.
    EXPECT_NEAR(im.depth[centre], 5.0 - (1.0 + std::sqrt(0.04 - 0.0025)), 1e-12);
    EXPECT_GT(im.image.at(50, 50, 0), 0.0f);
    EXPECT_EQ(im.image.at(50, 50, 2), 0.0f);
    int seen_far = 0;
    for (std::size_t p = 0; p < im.particle.size(); ++p) seen_far += im.particle[p] == far_id;
    EXPECT_GT(seen_far, 0);  // the far sphere shows around the near one
  }
}

TEST(ParticleRender, SpheresBehindTheCameraAreSkipped) {
  const view::CameraDesc cam = axis_camera(31);
  const SplatImage im = splat_spheres({{{0.0, 0.0, 6.0}, 0.3, {1.0, 0.0, 0.0}}, {{0.0, 0.0, 5.1}, 0.3, {1.0, 0.0, 0.0}}},
                                      cam, no_container());
  for (int id : im.particle) EXPECT_EQ(id, -1);
}

TEST(ParticleRender, ContainerFloorSeenFromAbove) {
  view::CameraDesc cam = axis_camera(21);
  cam.position = {0.55, 0.55, 3.0};
  cam.look_at = {0.55, 0.55, 0.0};
  SplatShading sh;
  sh.box_lo = Vec3(0.0);
  sh.box_hi = Vec3(1.0);
  sh.floor_tile = 0.1;
  const SplatImage im = splat_spheres({}, cam, sh);
  // Straight down through the centre onto (0.55, 0.55, 0): the floor tile (5, 5), even
  // parity, light grey 0.86.
  EXPECT_FLOAT_EQ(im.image.at(10, 10, 0), 0.86f);
  EXPECT_FLOAT_EQ(im.image.at(10, 10, 1), 0.86f);
}

TEST(ParticleRender, SameBitsForOneAndTwoThreads) {
  std::vector<SplatSphere> spheres;
  for (std::uint64_t i = 0; i < 3000; ++i) {
    Rng rng(5, {i});
    spheres.push_back({{rng.uniform(0.0, 1.0), rng.uniform(0.0, 1.0), rng.uniform(0.0, 1.0)}, 0.02,
                       {rng.uniform(), rng.uniform(), rng.uniform()}});
  }
  SplatShading sh;
  sh.box_lo = Vec3(-0.05);
  sh.box_hi = Vec3(1.05);
  const view::CameraDesc cam = default_particle_camera(sh.box_lo, sh.box_hi, 2, 96);
  SplatImage one, two;
  {
    ThreadScope t(1);
    one = splat_spheres(spheres, cam, sh);
  }
  {
    ThreadScope t(2);
    two = splat_spheres(spheres, cam, sh);
  }
  EXPECT_EQ(one.image.values(), two.image.values());
  EXPECT_EQ(one.particle, two.particle);
  int drawn = 0;
  for (int id : one.particle) drawn += id >= 0;
  EXPECT_GT(drawn, 96 * 96 / 10);
}

}  // namespace
}  // namespace lumiflow::sph
