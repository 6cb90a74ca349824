// NRenderer's pinhole camera (docs/seed.md#nrenderer-camera):
//   vfov clamped to [20°, 160°]; halfH = tan(vfov/2), halfW = aspect·halfH;
//   w = normalize(pos − lookAt), u = normalize(up × w), v = w × u;
//   lowerLeft = pos − halfW·u − halfH·v − w; H = 2 halfW u; V = 2 halfH v
//   shoot(s, t) = normalize(lowerLeft + s H + t V − pos), s to the right, t upwards.
// With the default camera (pos (0,0,−3), lookAt 0) image-right is −x.
// project() inverts shoot(); frame_box() places a camera that sees a whole box (the volume
// and particle renders of the euler and sph experiments use both).
#pragma once
#include <algorithm>
#include <cmath>
#include <numbers>

#include "view/ray.h"

namespace lumiflow::view {

// Image width or height in pixels (shipped: 32 to 500). 2^16 keeps pixel indices and the
// tile count far inside their types; memory estimates refuse large images long before.
inline constexpr int kMaxImageSide = 1 << 16;

// |coordinate| and sizes in scene units after every translation and scale (NRenderer's
// scenes span about 10^3). Squared distances then stay below 10^31, far from overflow, and
// every box bound is finite in single precision.
inline constexpr double kMaxSceneCoordinate = 1e15;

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
    u_ = u;
    v_ = v;
    w_ = w;
    half_w_ = half_w;
    half_h_ = half_h;
  }
  const CameraDesc& desc() const { return desc_; }
  int width() const { return desc_.width; }
  int height() const { return desc_.height; }
  // s, t in [0, 1]: fraction of the image width from the left and of the height from the bottom.
  Ray shoot(double s, double t) const {
    return {desc_.position, normalize(lower_left_ + s * horizontal_ + t * vertical_ - desc_.position)};
  }
  // The inverse of shoot(): the image coordinates (s, t) of the point p and its depth along
  // the viewing axis (−w; > 0 in front of the camera). s and t are meaningful only for depth > 0.
  struct Projection {
    double s = 0.0, t = 0.0, depth = 0.0;
  };
  Projection project(const Vec3& p) const {
    const Vec3 d = p - desc_.position;
    Projection r;
    r.depth = -dot(d, w_);
    if (!(r.depth > 0.0)) return r;
    // d / depth = −w + a u + b v lies on the image plane at distance 1.
    const double a = dot(d, u_) / r.depth, b = dot(d, v_) / r.depth;
    r.s = (a + half_w_) / (2.0 * half_w_);
    r.t = (b + half_h_) / (2.0 * half_h_);
    return r;
  }

 private:
  CameraDesc desc_;
  Vec3 lower_left_, horizontal_, vertical_;
  Vec3 u_, v_, w_;
  double half_w_ = 1.0, half_h_ = 1.0;
};

// A camera looking at the centre of the box [lo, hi] from the direction `towards_camera`
// (from the centre; need not be unit length), far enough that the box's bounding sphere fits
// the smaller of the two fields of view, with `up` as the up vector.
inline CameraDesc frame_box(const Vec3& lo, const Vec3& hi, const Vec3& towards_camera, const Vec3& up,
                            double fov_deg, int width, int height) {
  CameraDesc c;
  c.look_at = 0.5 * (lo + hi);
  c.up = up;
  c.fov_deg = std::clamp(fov_deg, 20.0, 160.0);
  c.width = width;
  c.height = height;
  const double half_v = 0.5 * c.fov_deg * std::numbers::pi / 180.0;
  const double half_h = std::atan(std::tan(half_v) * width / height);
  const double radius = 0.5 * length(hi - lo);
  const double distance = radius / std::sin(std::min(half_v, half_h));
  c.position = c.look_at + distance * normalize(towards_camera);
  return c;
}

}  // namespace lumiflow::view
