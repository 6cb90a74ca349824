// Mirror reflection and Snell refraction of directions, in vector form.
//
// Conventions (pbrt-v4 §9.2–9.3 use the outgoing direction; here, as in the seed report and
// NRenderer, `d` is the *incident* ray direction, travelling towards the surface):
//   reflect(d, n)  = d − 2 (d·n) n                                     mirror law, |result| = |d|
//   refract(d, n, η_i, η_t): η = η_i/η_t, cos θi = −d·n (n faces the incident side),
//     k = 1 − η² (1 − cos² θi);  k < 0 → total internal reflection (no direction);
//     t = η d + (η cos θi − √k) n                                     Snell's law, vector form
// Both take unit vectors; refract returns a unit vector.
#pragma once
#include <optional>

#include "core/vec.h"

namespace lumiflow::render {

inline Vec3 reflect(const Vec3& d, const Vec3& n) { return d - (2.0 * dot(d, n)) * n; }

// `n` must face the incident side (d·n ≤ 0); eta_i/eta_t: indices on the incident/transmitted side.
inline std::optional<Vec3> refract(const Vec3& d, const Vec3& n, double eta_i, double eta_t) {
  const double eta = eta_i / eta_t;
  const double cos_i = -dot(d, n);
  const double k = 1.0 - eta * eta * (1.0 - cos_i * cos_i);
  if (k < 0.0) return std::nullopt;  // total internal reflection
  return eta * d + (eta * cos_i - std::sqrt(k)) * n;
}

}  // namespace lumiflow::render
