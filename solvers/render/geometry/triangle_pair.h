// Two triangles against one ray at once: Möller & Trumbore 1997 in two double lanes (one SSE2
// register), for the BVH leaves of triangle meshes.
//
// Each lane performs exactly the operations of intersect_triangle (shapes.h), in the same
// order and with no fused multiply-add, so it returns the same t bit for bit; only the early
// exits are gone (a lane that would have exited computes on and is masked at the end, with no
// side effect: a zero determinant gives an infinite reciprocal, never a trap). A leaf of two
// triangles then costs about one scalar test instead of up to two.
#pragma once
#include <cstring>
#include <vector>

#include "render/geometry/shapes.h"

namespace lumiflow::render {

using Double2 = double __attribute__((vector_size(16)));

// Triangles as structure of arrays (v0, e1, e2 by coordinate), so that two consecutive
// triangles load as one register per coordinate.
class TriangleSoA {
 public:
  void assign(const std::vector<Triangle>& tris) {
    for (auto& c : coord_) c.assign(tris.size(), 0.0);
    for (std::size_t i = 0; i < tris.size(); ++i)
      for (int a = 0; a < 3; ++a) {
        coord_[a][i] = tris[i].v0[a];
        coord_[3 + a][i] = tris[i].e1[a];
        coord_[6 + a][i] = tris[i].e2[a];
      }
  }
  void clear() {
    for (auto& c : coord_) c.clear();
  }
  // Coordinate k (v0 x,y,z, e1 x,y,z, e2 x,y,z) of triangles i and i + 1.
  Double2 pair(int k, int i) const {
    Double2 v;
    std::memcpy(&v, coord_[k].data() + i, sizeof v);
    return v;
  }

 private:
  std::vector<double> coord_[9];
};

// t of triangles i and i + 1 in (t_min, t_max), or −1 for a lane that misses.
[[gnu::always_inline]] inline void intersect_triangle_pair(const TriangleSoA& tris, int i, const Ray& r, double t_min,
                                                           double t_max, double t[2]) {
  const Double2 zero = {0.0, 0.0}, one = {1.0, 1.0};
  Double2 d[3], e1[3], e2[3], s[3];
  for (int a = 0; a < 3; ++a) {
    d[a] = Double2{r.d[a], r.d[a]};
    e1[a] = tris.pair(3 + a, i);
    e2[a] = tris.pair(6 + a, i);
    s[a] = Double2{r.o[a], r.o[a]} - tris.pair(a, i);
  }
  // The same expressions as core/vec.h: cross component by component, dot summed from 0.
  auto cross = [](const Double2 a[3], const Double2 b[3], Double2 out[3]) {
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
  };
  auto dot = [&](const Double2 a[3], const Double2 b[3]) {
    Double2 sum = zero;
    for (int k = 0; k < 3; ++k) sum += a[k] * b[k];
    return sum;
  };
  Double2 p[3], q[3];
  cross(d, e2, p);
  const Double2 det = dot(e1, p);
  const Double2 inv = one / det;
  const Double2 b1 = dot(s, p) * inv;
  cross(s, e1, q);
  const Double2 b2 = dot(d, q) * inv;
  const Double2 tt = dot(e2, q) * inv;
  // A lane hits where intersect_triangle passes every test (NaN fails none of its exits
  // but fails t > t_min, as here).
  const auto miss = (det == zero) | (b1 < zero) | (b1 > one) | (b2 < zero) | (b1 + b2 > one);
  const auto inside = (tt > Double2{t_min, t_min}) & (tt < Double2{t_max, t_max});
  for (int l = 0; l < 2; ++l) t[l] = (!miss[l] && inside[l]) ? tt[l] : -1.0;
}

}  // namespace lumiflow::render
