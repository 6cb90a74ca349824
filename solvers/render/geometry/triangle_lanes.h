// Four triangles against one ray at once: Möller & Trumbore 1997 in four double lanes (one
// AVX register, two SSE2 ones), for the BVH leaves of triangle meshes.
//
// Each lane performs exactly the operations of intersect_triangle (shapes.h), in the same
// order and with no fused multiply-add, so it returns the same t bit for bit; only the early
// exits are gone (a lane that would have exited computes on and is masked at the end, with no
// side effect: a zero determinant gives an infinite reciprocal, never a trap). A leaf of up
// to four triangles then costs about one scalar test.
#pragma once
#include <cstring>
#include <vector>

#include "render/geometry/shapes.h"

namespace lumiflow::render {

using Double4 = double __attribute__((vector_size(32)));

// Triangles as structure of arrays (v0, e1, e2 by coordinate), so that consecutive triangles
// load as one register per coordinate. The arrays run kPad entries past the last triangle
// (zeros: a degenerate triangle no ray hits), so a load of four lanes from any triangle stays
// inside them.
class TriangleSoA {
 public:
  static constexpr int kPad = 3;
  void assign(const std::vector<Triangle>& tris) {
    for (auto& c : coord_) c.assign(tris.size() + kPad, 0.0);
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
  // Coordinate k (v0 x,y,z, e1 x,y,z, e2 x,y,z) of triangles i, i + 1, … (one per lane).
  template <class V>
  V lanes(int k, int i) const {
    static_assert(sizeof(V) <= sizeof(double) * (kPad + 1), "the padding covers the lanes past the end");
    V v;
    std::memcpy(&v, coord_[k].data() + i, sizeof v);
    return v;
  }

 private:
  std::vector<double> coord_[9];
};

// t of triangles i, i + 1, … (one per lane of V, e.g. Double4) in (t_min, t_max), or −1 for
// a lane that misses.
template <class V>
[[gnu::always_inline]] inline void intersect_triangles(const TriangleSoA& tris, int i, const Ray& r, double t_min,
                                                       double t_max, double* t) {
  constexpr int kLanes = sizeof(V) / sizeof(double);
  const V zero = V{} + 0.0, one = V{} + 1.0;
  V d[3], e1[3], e2[3], s[3];
  for (int a = 0; a < 3; ++a) {
    d[a] = V{} + r.d[a];
    e1[a] = tris.lanes<V>(3 + a, i);
    e2[a] = tris.lanes<V>(6 + a, i);
    s[a] = (V{} + r.o[a]) - tris.lanes<V>(a, i);
  }
  // The same expressions as core/vec.h: cross component by component, dot summed from 0.
  auto cross = [](const V a[3], const V b[3], V out[3]) {
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
  };
  auto dot = [&](const V a[3], const V b[3]) {
    V sum = zero;
    for (int k = 0; k < 3; ++k) sum += a[k] * b[k];
    return sum;
  };
  V p[3], q[3];
  cross(d, e2, p);
  const V det = dot(e1, p);
  const V inv = one / det;
  const V b1 = dot(s, p) * inv;
  cross(s, e1, q);
  const V b2 = dot(d, q) * inv;
  const V tt = dot(e2, q) * inv;
  // A lane hits where intersect_triangle passes every test (NaN fails none of its exits
  // but fails t > t_min, as here).
  const auto miss = (det == zero) | (b1 < zero) | (b1 > one) | (b2 < zero) | (b1 + b2 > one);
  const auto inside = (tt > V{} + t_min) & (tt < V{} + t_max);
  for (int l = 0; l < kLanes; ++l) t[l] = (!miss[l] && inside[l]) ? tt[l] : -1.0;
}

}  // namespace lumiflow::render
