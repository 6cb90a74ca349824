// Four-wide BVH for traversal: the binary SAH tree (bvh.h) collapsed so that each node holds
// up to four child boxes, stored as structure-of-arrays floats and tested against a ray in
// one 4-wide slab test (Ernst & Greiner 2008, "Multi bounding volume hierarchies"; Wald,
// Benthin & Boulos 2008, "Getting rid of packets"). Leaves are not nodes: a child slot is
// either an interior node or a run of primitives, so a leaf costs no extra memory fetch.
//
// Conservative single-precision slab test. The ray is double; its origin is rounded to float,
// so each slab plane is tested against an origin moved by the rounding bound toward the side
// that can only enlarge the interval (near planes toward the box, far planes away from it),
// and the far distance is scaled by 1 + 2γ₃ for the rounding of the subtraction and product
// (pbrt-v4 §6.8.2 does the same for its float rays). A box the exact ray meets is never
// culled; a box it barely misses may be visited, which costs time, never a wrong hit: the
// primitives themselves are intersected in double.
//
// Traversal order (closest hit): the children a ray meets are visited nearest entry first;
// the others go on a stack with their entry distance and are dropped when popped beyond the
// current closest hit. Any hit (shadow rays): no ordering, first blocker wins.
#pragma once
#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include "render/geometry/bvh.h"
#include "render/geometry/ray.h"

#if defined(__SSE__)
#include <xmmintrin.h>
#endif

namespace lumiflow::render {

using Float4 = float __attribute__((vector_size(16)));

struct WideNode {
  // bounds[a] = lower faces on axis a, bounds[3 + a] = upper faces, one lane per child.
  // An empty slot has lower = +∞, upper = −∞: no ray meets it.
  Float4 bounds[6];
  std::int32_t ref[4];    // interior: node index; leaf: first primitive (in order() order)
  std::int32_t count[4];  // > 0: leaf with that many primitives; 0: interior; −1: empty slot
};

// Per-ray constants of the 4-wide slab test.
struct WideRay {
  Float4 inv[3];            // 1/d per axis, broadcast
  Float4 org_near[3];       // origin for the near planes, moved by the rounding bound
  Float4 org_far[3];        // origin for the far planes
  int near_plane[3], far_plane[3];  // indices into WideNode::bounds

  explicit WideRay(const Ray& r) {
    for (int a = 0; a < 3; ++a) {
      const double inv_d = 1.0 / r.d[a];
      const bool neg = std::signbit(inv_d);
      const float o = static_cast<float>(r.o[a]);
      // |o − fl(o)| ≤ 2⁻²⁴|o|; 2⁻²² also absorbs the rounding of o ± pad itself.
      const float pad = static_cast<float>(std::fabs(r.o[a]) * 0x1p-22) + 1e-30f;
      const float s = neg ? -1.0f : 1.0f;
      const float inv_f = static_cast<float>(inv_d);
      inv[a] = Float4{inv_f, inv_f, inv_f, inv_f};
      const float on = o + s * pad, of = o - s * pad;
      org_near[a] = Float4{on, on, on, on};
      org_far[a] = Float4{of, of, of, of};
      near_plane[a] = neg ? 3 + a : a;
      far_plane[a] = neg ? a : 3 + a;
    }
  }

  // Lanes whose box the ray meets within [t_min, t_max], as a 4-bit mask; t_near gets the
  // entry distances.
  [[gnu::always_inline]] int hit(const WideNode& n, float t_min, float t_max, Float4& t_near) const {
    constexpr float kGrow = 1.0f + 2.0f * (3.0f * 0x1p-24f) / (1.0f - 3.0f * 0x1p-24f);
    Float4 lo = Float4{t_min, t_min, t_min, t_min};
    Float4 hi = Float4{t_max, t_max, t_max, t_max};
    for (int a = 0; a < 3; ++a) {
      const Float4 t0 = (n.bounds[near_plane[a]] - org_near[a]) * inv[a];
      const Float4 t1 = (n.bounds[far_plane[a]] - org_far[a]) * inv[a];
      // NaN (0 · ∞ on a slab face) keeps the previous bound.
      lo = t0 > lo ? t0 : lo;
      hi = t1 < hi ? t1 : hi;
    }
    hi *= kGrow;  // after the min: one product instead of three, the same bound
    t_near = lo;
#if defined(__SSE__)
    return _mm_movemask_ps(reinterpret_cast<__m128>(lo <= hi));
#else
    const auto m = lo <= hi;
    return (m[0] & 1) | (m[1] & 2) | (m[2] & 4) | (m[3] & 8);
#endif
  }
};

// Float bounds for the traversal's interval: t_min rounded down, t_max rounded up (one ulp
// step by the bit pattern, valid for the finite non-negative distances used here; ∞ stays).
inline float float_below(double t) {
  const float f = static_cast<float>(t);
  if (!(static_cast<double>(f) > t)) return f;
  return f > 0.0f ? std::bit_cast<float>(std::bit_cast<std::uint32_t>(f) - 1u) : std::nextafter(f, -INFINITY);
}
inline float float_above(double t) {
  const float f = static_cast<float>(t);
  if (!(static_cast<double>(f) < t)) return f;
  return f >= 0.0f ? std::bit_cast<float>(std::bit_cast<std::uint32_t>(f) + 1u) : std::nextafter(f, INFINITY);
}

class WideBvh {
 public:
  // Collapses `binary` (its order() is kept: leaves index the same primitive runs).
  void build(const Bvh& binary);
  bool empty() const { return nodes_.empty(); }
  const std::vector<WideNode>& nodes() const { return nodes_; }

  // Closest hit: `hit(first, count, t_max)` intersects the primitives first..first+count−1
  // and lowers t_max on a hit.
  template <class F>
  void closest(const Ray& r, double t_min, double& t_max, F&& hit) const {
    if (nodes_.empty()) return;
    const WideRay ray(r);
    const float tmin_f = float_below(t_min);
    float tmax_f = float_above(t_max);  // follows t_max, updated after each leaf
    struct Entry {
      std::int32_t ref, count;
      float t;
    };
    Entry stack[kStackSize];
    int sp = 0;
    Entry cur{0, 0, 0.0f};
    for (;;) {
      if (cur.count > 0) {
        hit(cur.ref, cur.count, t_max);
        tmax_f = float_above(t_max);
      } else {
        const WideNode& n = nodes_[static_cast<std::size_t>(cur.ref)];
        Float4 t_near;
        int mask = ray.hit(n, tmin_f, tmax_f, t_near);
        if (mask != 0) {
          // Gather the children met, sorted by entry distance (insertion sort of ≤ 4; one
          // or two, the common cases, need at most one comparison).
          const int first = __builtin_ctz(static_cast<unsigned>(mask));
          mask &= mask - 1;
          Entry met[4];
          met[0] = Entry{n.ref[first], n.count[first], t_near[first]};
          int k = 1;
          while (mask != 0) {
            const int lane = __builtin_ctz(static_cast<unsigned>(mask));
            mask &= mask - 1;
            const Entry e{n.ref[lane], n.count[lane], t_near[lane]};
            int j = k++;
            while (j > 0 && met[j - 1].t > e.t) { met[j] = met[j - 1]; --j; }
            met[j] = e;
          }
          // Farther ones on the stack (farthest deepest), the nearest now.
          for (int j = k - 1; j > 0; --j) stack[sp++] = met[j];
          cur = met[0];
          continue;
        }
      }
      // Pop, dropping entries that start beyond the closest hit found so far.
      for (;;) {
        if (sp == 0) return;
        cur = stack[--sp];
        if (cur.t <= tmax_f) break;
      }
    }
  }

  // Any hit: `hit(first, count)` returns true when one of those primitives blocks the ray.
  template <class F>
  bool any(const Ray& r, double t_min, double t_max, F&& hit) const {
    if (nodes_.empty()) return false;
    const WideRay ray(r);
    const float tmin_f = float_below(t_min), tmax_f = float_above(t_max);
    std::int32_t stack[kStackSize];
    int sp = 0;
    stack[sp++] = 0;
    while (sp > 0) {
      const WideNode& n = nodes_[static_cast<std::size_t>(stack[--sp])];
      Float4 t_near;
      int mask = ray.hit(n, tmin_f, tmax_f, t_near);
      while (mask != 0) {
        const int lane = __builtin_ctz(static_cast<unsigned>(mask));
        mask &= mask - 1;
        if (n.count[lane] > 0) {
          if (hit(n.ref[lane], n.count[lane])) return true;
        } else {
          stack[sp++] = n.ref[lane];
        }
      }
    }
    return false;
  }

 private:
  // Each level pushes at most 3 entries and the binary tree is at most 61 deep (bvh.cpp), so
  // the collapsed tree (depth ≤ 61) never needs more than 3·61 + 1.
  static constexpr int kStackSize = 3 * 61 + 4;
  std::vector<WideNode> nodes_;
};

}  // namespace lumiflow::render
