// The 100k-triangle sphere of the render benchmarks (BM_PrimaryRays/scene:3 and the Embree
// anchor): a 224 × 224 UV sphere of radius 1 at the origin, seen from z = -3.
#pragma once
#include "render/geometry/mesh_gen.h"
#include "render/scene/scene.h"

namespace lumiflow::render {

inline Scene sphere_mesh_scene(Accel accel) {
  Scene s;
  Material m;
  m.diffuse = Vec3(0.7);
  s.add_material(m);
  for (const Triangle& t : uv_sphere({0, 0, 0}, 1.0, 224, 224)) s.add_triangle(t, 0);
  s.camera.position = {0, 0, -3};
  s.camera.look_at = {0, 0, 0};
  s.point_lights.push_back({Vec3(1.0), {2, 3, -3}});
  s.prepare(accel);
  return s;
}

}  // namespace lumiflow::render
