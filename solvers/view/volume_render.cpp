#include "view/volume_render.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/parallel.h"
#include "view/box_outline.h"

namespace lumiflow::view {
CameraDesc default_volume_camera(const Vec<3, int>& cells, double h) {
  const double az = 35.0 * std::numbers::pi / 180.0, el = 20.0 * std::numbers::pi / 180.0;
  const Vec3 towards{-std::cos(el) * std::cos(az), -std::cos(el) * std::sin(az), std::sin(el)};
  const Vec3 size{cells[0] * h, cells[1] * h, cells[2] * h};
  return frame_box(Vec3(0.0), size, towards, Vec3{0.0, 0.0, 1.0}, 40.0, 256, 256);
}

}  // namespace lumiflow::view
