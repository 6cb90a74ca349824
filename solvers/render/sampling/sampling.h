// Hemisphere sampling and local frames.
//   uniform hemisphere (NRenderer HemiSphere): z = ξ1, r = √(1 − z²), φ = 2π ξ2; pdf 1/(2π)
//   cosine hemisphere (Malley's method, pbrt-v4 §A.5.3): concentric disk, z = √(1 − r²);
//     pdf cos θ / π
//   ONB around n (NRenderer Onb): w = n, a = (0,1,0) if |n.x| > 0.9 else (1,0,0),
//     v = normalize(w × a), u = w × v; local (x, y, z) → x u + y v + z w
#pragma once
#include <cmath>
#include <numbers>

#include "core/rng.h"
#include "core/vec.h"

namespace lumiflow::render {

inline constexpr double kPi = std::numbers::pi;

struct Onb {
  Vec3 u, v, w;
  explicit Onb(const Vec3& n) {
    w = n;
    const Vec3 a = std::abs(n[0]) > 0.9 ? Vec3(0.0, 1.0, 0.0) : Vec3(1.0, 0.0, 0.0);
    v = normalize(cross(w, a));
    u = cross(w, v);
  }
  Vec3 to_world(const Vec3& l) const { return l[0] * u + l[1] * v + l[2] * w; }
};

inline Vec3 sample_uniform_hemisphere(double u1, double u2) {
  const double z = u1;
  const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
  const double phi = 2.0 * kPi * u2;
  return {r * std::cos(phi), r * std::sin(phi), z};
}
inline constexpr double uniform_hemisphere_pdf() { return 1.0 / (2.0 * kPi); }

// Shirley–Chiu concentric mapping of [0,1)² onto the unit disk.
inline Vec2 sample_concentric_disk(double u1, double u2) {
  const double a = 2.0 * u1 - 1.0, b = 2.0 * u2 - 1.0;
  if (a == 0.0 && b == 0.0) return {0.0, 0.0};
  double r, theta;
  if (std::abs(a) > std::abs(b)) { r = a; theta = (kPi / 4.0) * (b / a); }
  else { r = b; theta = kPi / 2.0 - (kPi / 4.0) * (a / b); }
  return {r * std::cos(theta), r * std::sin(theta)};
}

inline Vec3 sample_cosine_hemisphere(double u1, double u2) {
  const Vec2 d = sample_concentric_disk(u1, u2);
  const double z = std::sqrt(std::max(0.0, 1.0 - d[0] * d[0] - d[1] * d[1]));
  return {d[0], d[1], z};
}
inline double cosine_hemisphere_pdf(double cos_theta) { return cos_theta / kPi; }

}  // namespace lumiflow::render
