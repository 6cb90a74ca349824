// NRenderer's pinhole camera (framework-facts §1.3):
//   vfov clamped to [20°, 160°]; halfH = tan(vfov/2), halfW = aspect·halfH;
//   w = normalize(pos − lookAt), u = normalize(up × w), v = w × u;
//   lowerLeft = pos − halfW·u − halfH·v − w; H = 2 halfW u; V = 2 halfH v
//   shoot(s, t) = normalize(lowerLeft + s H + t V − pos), s to the right, t upwards.
// With the default camera (pos (0,0,−3), lookAt 0) image-right is −x.
#pragma once
#include <algorithm>
#include <cmath>
#include <numbers>

#include "render/geometry/ray.h"

namespace lumiflow::render {

struct CameraDesc {
  Vec3 position{0.0, 0.0, -3.0};
  Vec3 look_at{0.0, 0.0, 0.0};
  Vec3 up{0.0, 1.0, 0.0};
  double fov_deg = 40.0;  // vertical field of view, degrees
  int width = 500;        // pixels
  int height = 500;
};

class Camera {
 public:
  Camera() : Camera(CameraDesc{}) {}
  explicit Camera(const CameraDesc& c) : desc_(c) {
    const double fov = std::clamp(c.fov_deg, 20.0, 160.0) * std::numbers::pi / 180.0;
    const double aspect = static_cast<double>(c.width) / static_cast<double>(c.height);
    const double half_h = std::tan(fov / 2.0), half_w = aspect * half_h;
    const Vec3 w = normalize(c.position - c.look_at);
    const Vec3 u = normalize(cross(c.up, w));
    const Vec3 v = cross(w, u);
    lower_left_ = c.position - half_w * u - half_h * v - w;
    horizontal_ = 2.0 * half_w * u;
    vertical_ = 2.0 * half_h * v;
  }
  const CameraDesc& desc() const { return desc_; }
  int width() const { return desc_.width; }
  int height() const { return desc_.height; }
  // s, t in [0, 1]: fraction of the image width from the left and of the height from the bottom.
  Ray shoot(double s, double t) const {
    return {desc_.position, normalize(lower_left_ + s * horizontal_ + t * vertical_ - desc_.position)};
  }

 private:
  CameraDesc desc_;
  Vec3 lower_left_, horizontal_, vertical_;
};

}  // namespace lumiflow::render
