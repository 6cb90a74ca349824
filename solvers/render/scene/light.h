// Lights (NRenderer: positions absolute, never translated with a model).
//   point        intensity I at position (ray cast and Whitted: no 1/r² fall-off, as NRenderer)
//   area         radiance L over the parallelogram corner + a u + b v, two-sided (NRenderer)
//   directional  irradiance E arriving along `direction`
#pragma once
#include "render/geometry/shapes.h"

namespace lumiflow::render {

struct PointLight {
  Vec3 intensity{1.0, 1.0, 1.0};
  Vec3 position;
};

struct AreaLight {
  Vec3 radiance{1.0, 1.0, 1.0};
  Parallelogram shape;
};

struct DirectionalLight {
  Vec3 irradiance{1.0, 1.0, 1.0};
  Vec3 direction{0.0, -1.0, 0.0};  // unit, the way the light travels
};

}  // namespace lumiflow::render
