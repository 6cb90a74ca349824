// The pinhole camera (NRenderer semantics): project() inverts shoot(); frame_box() keeps a
// whole box in view; the JSON camera reader keeps absent keys and rejects a degenerate up.
#include <gtest/gtest.h>

#include "core/rng.h"
#include "view/camera.h"
#include "view/camera_json.h"

namespace lumiflow::view {
namespace {

TEST(Camera, ProjectInvertsShoot) {
  CameraDesc d;
  d.position = {1.0, -2.0, 3.0};
  d.look_at = {0.2, 0.5, -0.4};
  d.up = {0.0, 0.0, 1.0};
  d.fov_deg = 35.0;
  d.width = 320;
  d.height = 200;
  const Camera cam(d);
  for (std::uint64_t i = 0; i < 100; ++i) {
    Rng rng(1, {i});
    const double s = rng.uniform(), t = rng.uniform(), k = rng.uniform(0.1, 10.0);
    const Ray r = cam.shoot(s, t);
    const Camera::Projection p = cam.project(r.at(k));
    EXPECT_NEAR(p.s, s, 1e-12);
    EXPECT_NEAR(p.t, t, 1e-12);
    EXPECT_NEAR(p.depth, k * dot(r.d, normalize(d.look_at - d.position)), 1e-12);
  }
  EXPECT_LT(cam.project(d.position + (d.position - d.look_at)).depth, 0.0);  // behind
}

TEST(Camera, FrameBoxSeesTheWholeBox) {
  const Vec3 lo{0.0, 0.0, 0.0}, hi{6.0, 18.0, 18.0};
  for (const Vec3 towards : {Vec3{-1.0, -0.7, 0.4}, Vec3{0.3, -1.0, 0.5}}) {
    const CameraDesc d = frame_box(lo, hi, towards, {0.0, 0.0, 1.0}, 40.0, 300, 200);
    const Camera cam(d);
    EXPECT_EQ(d.look_at, Vec3(3.0, 9.0, 9.0));
    for (int c = 0; c < 8; ++c) {
      const Vec3 q{c & 1 ? hi[0] : lo[0], c & 2 ? hi[1] : lo[1], c & 4 ? hi[2] : lo[2]};
      const Camera::Projection p = cam.project(q);
      EXPECT_GT(p.depth, 0.0);
      EXPECT_GE(p.s, 0.0);
      EXPECT_LE(p.s, 1.0);
      EXPECT_GE(p.t, 0.0);
      EXPECT_LE(p.t, 1.0);
    }
  }
}

TEST(Camera, JsonReaderKeepsAbsentKeysAndRejectsADegenerateUp) {
  CameraDesc d = frame_box(Vec3(0.0), Vec3(1.0), {1.0, 1.0, 1.0}, {0.0, 0.0, 1.0}, 40.0, 64, 48);
  const Vec3 pos = d.position;
  const Json j = Json::parse(R"({"width": 100, "fov_deg": 30})");
  read_camera(ParamReader(j, "/camera"), d);
  EXPECT_EQ(d.width, 100);
  EXPECT_EQ(d.height, 48);
  EXPECT_EQ(d.fov_deg, 30.0);
  EXPECT_EQ(d.position, pos);
  const Json bad = Json::parse(R"({"position": [0, 0, 5], "look_at": [0, 0, 0], "up": [0, 0, 1]})");
  EXPECT_THROW(read_camera(ParamReader(bad, "/camera"), d), ParamError);
  const Json typo = Json::parse(R"({"fov": 30})");
  EXPECT_THROW(read_camera(ParamReader(typo, "/camera"), d), ParamError);
}

}  // namespace
}  // namespace lumiflow::view
