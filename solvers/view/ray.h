// Rays and axis-aligned boxes.
#pragma once
#include <algorithm>
#include <limits>

#include "core/vec.h"

namespace lumiflow::view {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

// o + t d for t in (t_min, t_max). `d` need not be unit length (NRenderer's path tracer
// keeps unnormalised normals), but every integrator here passes unit directions.
struct Ray {
  Vec3 o;
  Vec3 d;
  Vec3 at(double t) const { return o + t * d; }
};

struct Aabb {
  Vec3 lo{kInfinity, kInfinity, kInfinity};
  Vec3 hi{-kInfinity, -kInfinity, -kInfinity};

  void expand(const Vec3& p) { lo = min(lo, p); hi = max(hi, p); }
  void expand(const Aabb& b) { lo = min(lo, b.lo); hi = max(hi, b.hi); }
  Vec3 centre() const { return 0.5 * (lo + hi); }
  double surface_area() const {
    if (lo[0] > hi[0]) return 0.0;
    const Vec3 e = hi - lo;
    return 2.0 * (e[0] * e[1] + e[1] * e[2] + e[2] * e[0]);
  }
  // Slab test (Kay & Kajiya 1986) with precomputed reciprocal direction.
  bool hit(const Vec3& o, const Vec3& inv_d, double t_min, double t_max) const {
    for (int a = 0; a < 3; ++a) {
      double t0 = (lo[a] - o[a]) * inv_d[a];
      double t1 = (hi[a] - o[a]) * inv_d[a];
      if (inv_d[a] < 0.0) std::swap(t0, t1);
      // NaN (0 · ∞ on a slab face) keeps the previous bound.
      t_min = t0 > t_min ? t0 : t_min;
      t_max = t1 < t_max ? t1 : t_max;
      if (t_max < t_min) return false;
    }
    return true;
  }
};

}  // namespace lumiflow::view
