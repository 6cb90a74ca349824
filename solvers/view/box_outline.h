// The twelve edges of an axis-aligned box as lines of a constant width on screen, for the
// outlines of the euler volume renders and the sph particle renders.
//
// A ray "hits" an edge when its closest approach to the edge segment is within
// half_width_per_distance × (distance along the ray), i.e. a line of constant angular width
// (half_width_per_distance = tan(vfov/2) / H · pixels is that many pixels wide at the image
// centre). An edge is *front* when both faces it joins face the camera (seen from outside);
// the other edges lie on the far side or on the silhouette of the box.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "view/ray.h"

namespace lumiflow::view {

class BoxOutline {
 public:
  struct Hit {
    bool hit = false;
    bool front = false;
    double t = std::numeric_limits<double>::infinity();  // ray distance of the closest approach
  };

  BoxOutline(const Vec3& lo, const Vec3& hi, const Vec3& eye) {
    int k = 0;
    for (int a = 0; a < 3; ++a) {
      const int b = (a + 1) % 3, c = (a + 2) % 3;
      for (int sb = 0; sb < 2; ++sb)
        for (int sc = 0; sc < 2; ++sc) {
          Edge& e = edges_[static_cast<std::size_t>(k++)];
          e.p0 = lo;
          e.p0[b] = sb ? hi[b] : lo[b];
          e.p0[c] = sc ? hi[c] : lo[c];
          e.dir = Vec3(0.0);
          e.dir[a] = hi[a] - lo[a];
          const bool front_b = sb ? eye[b] > hi[b] : eye[b] < lo[b];
          const bool front_c = sc ? eye[c] > hi[c] : eye[c] < lo[c];
          e.front = front_b && front_c;
        }
    }
  }

  // The edge hit nearest along the ray (unit direction), if any.
  Hit find(const Ray& ray, double half_width_per_distance) const {
    Hit best;
    for (const Edge& e : edges_) {
      // Closest points of the ray line and the edge line, the edge parameter clamped to [0, 1].
      const Vec3 w0 = ray.o - e.p0;
      const double b = dot(ray.d, e.dir), c = dot(e.dir, e.dir), d = dot(ray.d, w0), f = dot(e.dir, w0);
      const double denom = c - b * b;  // |ray.d| = 1
      if (!(c > 0.0) || !(denom > 1e-12 * c)) continue;  // degenerate or parallel to the ray
      const double s = std::clamp((f - b * d) / denom, 0.0, 1.0);
      const Vec3 q = e.p0 + s * e.dir;
      const double t = dot(q - ray.o, ray.d);
      if (!(t > 0.0)) continue;
      if (length(ray.at(t) - q) > half_width_per_distance * t) continue;
      if (t < best.t) best = {true, e.front, t};
    }
    return best;
  }

 private:
  struct Edge {
    Vec3 p0, dir;
    bool front = false;
  };
  std::array<Edge, 12> edges_{};
};

}  // namespace lumiflow::view
