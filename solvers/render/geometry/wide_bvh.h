// Wide BVH for traversal: the binary SAH tree (bvh.h) collapsed so that each node holds up
// to kWidth child boxes, stored as structure-of-arrays floats and tested against a ray in
// one kWidth-wide slab test (Ernst & Greiner 2008, "Multi bounding volume hierarchies"; Wald,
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
//
// A ray with a NaN or infinite component (or an origin beyond single precision), or a NaN
// interval, hits nothing: the slab test keeps the previous bound on NaN (right for 0 · ∞ on
// a slab face of a finite ray), so such a ray would meet every slot, the empty ones
// (count −1, ref 0) included, and the any-hit traversal pushed those as interior nodes
// (the root, again and again) until its stack overflowed. It now also skips them.
#pragma once
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <utility>
#include <vector>

#include "render/geometry/bvh.h"
#include "render/view_types.h"

#if defined(__AVX__)
#include <immintrin.h>
#elif defined(__SSE__)
#include <xmmintrin.h>
#endif

namespace lumiflow::render {

// Children per node: 8 where the target has 8-lane float vectors (AVX), else 4. Traversal
// is bound by the latency of the chain node → mask → child, so fewer, wider levels pay
// (sphere100k primary rays: 7.4 nodes per ray instead of 10.8, 48 instead of 57 ms per
// 500² frame); without AVX an 8-lane node spills the ray's 18 registers and is slower.
#if defined(__AVX__)
inline constexpr int kWidth = 8;
#else
inline constexpr int kWidth = 4;
#endif
using FloatW = float __attribute__((vector_size(4 * kWidth)));
using IntW = std::int32_t __attribute__((vector_size(4 * kWidth)));

struct WideNode {
  // bounds[a] = lower faces on axis a, bounds[3 + a] = upper faces, one lane per child.
  // An empty slot has lower = +∞, upper = −∞: no ray meets it.
  FloatW bounds[6];
  std::int32_t ref[kWidth];    // interior: node index; leaf: first primitive (in order() order)
  std::int32_t count[kWidth];  // > 0: leaf with that many primitives; 0: interior; −1: empty slot
};

// The sign bits of a lane comparison as a mask, one bit per lane (any vector of 4, 8 or 16
// 32-bit lanes: kWidth children, or the rays of a packet, wide_packet.h).
template <class V>
[[gnu::always_inline]] inline unsigned sign_mask(const V& m) {
  constexpr int kLanes = static_cast<int>(sizeof(V) / 4);
  static_assert(kLanes % 4 == 0 && kLanes <= 32, "whole groups of four 32-bit lanes");
#if defined(__AVX__)
  if constexpr (kLanes == 8) {  // one instruction instead of two halves, shifted and joined
    __m256 all;
    std::memcpy(&all, &m, 32);
    return static_cast<unsigned>(_mm256_movemask_ps(all));
  }
#endif
#if defined(__SSE__)
  unsigned bits = 0;
  for (int q = 0; q < kLanes / 4; ++q) {
    __m128 part;
    std::memcpy(&part, reinterpret_cast<const char*>(&m) + 16 * q, 16);
    bits |= static_cast<unsigned>(_mm_movemask_ps(part)) << (4 * q);
  }
  return bits;
#else
  unsigned bits = 0;
  for (int l = 0; l < kLanes; ++l) bits |= static_cast<unsigned>(m[l] & 1) << l;
  return bits;
#endif
}
[[gnu::always_inline]] inline unsigned lane_mask(const IntW& m) { return sign_mask(m); }

// Whether the traversal may run: a finite direction, an origin whose float rounding (and
// the pad added to it) stays finite, and an interval that is not NaN. Scene coordinates are
// bounded far below (limits.h), so no ray of a scene read from a file is refused.
inline bool traversable(const Ray& r, double t_min, double t_max) {
  constexpr double kMaxOrigin = 1e30;
  for (int a = 0; a < 3; ++a)
    if (!(std::fabs(r.o[a]) <= kMaxOrigin) || !std::isfinite(r.d[a])) return false;
  return t_min <= t_max;
}

// Per-ray constants of the wide slab test.
struct WideRay {
  FloatW inv[3];            // 1/d per axis, broadcast
  FloatW org_near[3];       // origin for the near planes, moved by the rounding bound
  FloatW org_far[3];        // origin for the far planes
  FloatW inv_far[3];        // 1/d · kGrow: the far planes' distances come out grown
  int near_plane[3], far_plane[3];  // indices into WideNode::bounds

  WideRay() = default;  // for arrays of them (a packet's rays), assigned before use
  explicit WideRay(const Ray& r) {
    for (int a = 0; a < 3; ++a) {
      const double inv_d = 1.0 / r.d[a];
      const bool neg = std::signbit(inv_d);
      const float o = static_cast<float>(r.o[a]);
      // |o − fl(o)| ≤ 2⁻²⁴|o|; 2⁻²² also absorbs the rounding of o ± pad itself.
      const float pad = static_cast<float>(std::fabs(r.o[a]) * 0x1p-22) + 1e-30f;
      const float s = neg ? -1.0f : 1.0f;
      const float inv_f = static_cast<float>(inv_d);
      inv[a] = inv_f - FloatW{};
      inv_far[a] = inv_f * kGrow - FloatW{};
      const float on = o + s * pad, of = o - s * pad;
      org_near[a] = on - FloatW{};
      org_far[a] = of - FloatW{};
      near_plane[a] = neg ? 3 + a : a;
      far_plane[a] = neg ? a : 3 + a;
    }
  }

  // Lanes whose box the ray meets within [t_min, t_max], as a kWidth-bit mask; t_near gets
  // the entry distances.
  [[gnu::always_inline]] unsigned hit(const WideNode& n, float t_min, float t_max, FloatW& t_near) const {
    return lane_mask(hit_lanes(n, t_min, t_max, t_near));
  }
  // The far distance's growth for the rounding of the subtraction and product (1 + 2γ₃).
  static constexpr float kGrow = 1.0f + 2.0f * (3.0f * 0x1p-24f) / (1.0f - 3.0f * 0x1p-24f);
  // The same test as a lane mask (−1 where the box is met, 0 elsewhere).
  [[gnu::always_inline]] IntW hit_lanes(const WideNode& n, float t_min, float t_max, FloatW& t_near) const {
    // The far distances grown by kGrow: min(a, b)·kGrow rounds as min(a·kGrow, b·kGrow), and
    // (x · 1/d)·kGrow and x · (1/d · kGrow) have the same worst case (two roundings each),
    // so the bound is the one the growth after the min gave, one product shorter per node.
    FloatW lo = t_min - FloatW{};
    FloatW hi = t_max * kGrow - FloatW{};
    for (int a = 0; a < 3; ++a) {
      const FloatW t0 = (n.bounds[near_plane[a]] - org_near[a]) * inv[a];
      const FloatW t1 = (n.bounds[far_plane[a]] - org_far[a]) * inv_far[a];
      // NaN (0 · ∞ on a slab face) keeps the previous bound.
      lo = t0 > lo ? t0 : lo;
      hi = t1 < hi ? t1 : hi;
    }
    t_near = lo;
    return lo <= hi;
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

// What a closest-hit traversal did: node tests, leaves opened and primitives tested. The
// counts are deterministic, so benchmarks can track the tree's quality apart from timing
// noise. The default counter does nothing and costs nothing.
struct TraversalCounts {
  std::int64_t nodes = 0, leaves = 0, primitives = 0;
};
struct NoTraversalCount {
  void node() const {}
  void leaf(int) const {}
};
struct TraversalCounter {
  TraversalCounts* counts;
  void node() const { ++counts->nodes; }
  void leaf(int primitives) const {
    ++counts->leaves;
    counts->primitives += primitives;
  }
};

class WideBvh {
 public:
  // Collapses `binary` (its order() is kept: leaves index the same primitive runs).
  void build(const Bvh& binary);
  bool empty() const { return nodes_.empty(); }
  const std::vector<WideNode>& nodes() const { return nodes_; }

  // Closest hit: `hit(first, count, t_max)` intersects the primitives first..first+count−1
  // and lowers t_max on a hit; `count` sees every node test and leaf.
  template <class F, class Count = NoTraversalCount>
  void closest(const Ray& r, double t_min, double& t_max, F&& hit, Count count = {}) const {
    if (nodes_.empty() || !traversable(r, t_min, t_max)) return;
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
      // Descend: from each interior node go on to the nearest child met, the others onto
      // the stack. One child met (about half the nodes of a mesh) and two (a quarter) take
      // no loop; three or four are insertion-sorted.
      while (cur.count == 0) {
        const WideNode& n = nodes_[static_cast<std::size_t>(cur.ref)];
        FloatW t_near;
        count.node();
        unsigned mask = ray.hit(n, tmin_f, tmax_f, t_near);
        if (mask == 0) goto pop;
        const int l0 = __builtin_ctz(mask);
        mask &= mask - 1;
        Entry e0{n.ref[l0], n.count[l0], t_near[l0]};
        if (mask == 0) { cur = e0; continue; }
        const int l1 = __builtin_ctz(mask);
        mask &= mask - 1;
        Entry e1{n.ref[l1], n.count[l1], t_near[l1]};
        if (e1.t < e0.t) std::swap(e0, e1);
        if (mask == 0) {
          stack[sp++] = e1;
          cur = e0;
          continue;
        }
        Entry met[kWidth] = {e0, e1};
        int k = 2;
        while (mask != 0) {
          const int lane = __builtin_ctz(mask);
          mask &= mask - 1;
          const Entry e{n.ref[lane], n.count[lane], t_near[lane]};
          int j = k++;
          while (j > 0 && met[j - 1].t > e.t) { met[j] = met[j - 1]; --j; }
          met[j] = e;
        }
        // Farther ones on the stack (farthest deepest), the nearest now.
        for (int j = k - 1; j > 0; --j) stack[sp++] = met[j];
        cur = met[0];
      }
      // A leaf: its primitives, then the closest hit bounds what is left on the stack.
      count.leaf(cur.count);
      hit(cur.ref, cur.count, t_max);
      tmax_f = float_above(t_max);
    pop:
      // Pop, dropping entries that start beyond the closest hit found so far.
      for (;;) {
        if (sp == 0) return;
        cur = stack[--sp];
        if (cur.t <= tmax_f) break;
      }
    }
  }

  // Any hit: `hit(first, count)` returns true when one of those primitives blocks the ray.
  // The met children in slot order, each leaf as soon as it is met: no sort. Nearest or
  // farthest child first took 6–41 % and 9–14 % longer on BM_ShadowRays' rays
  // (docs/performance.md#ray-traversal-against-embree).
  template <class F>
  bool any(const Ray& r, double t_min, double t_max, F&& hit) const {
    if (nodes_.empty() || !traversable(r, t_min, t_max)) return false;
    const WideRay ray(r);
    const float tmin_f = float_below(t_min), tmax_f = float_above(t_max);
    std::int32_t stack[kStackSize];
    int sp = 0;
    stack[sp++] = 0;
    while (sp > 0) {
      const WideNode& n = nodes_[static_cast<std::size_t>(stack[--sp])];
      FloatW t_near;
      unsigned mask = ray.hit(n, tmin_f, tmax_f, t_near);
      while (mask != 0) {
        const int lane = __builtin_ctz(static_cast<unsigned>(mask));
        mask &= mask - 1;
        if (n.count[lane] > 0) {
          if (hit(n.ref[lane], n.count[lane])) return true;
        } else if (n.count[lane] == 0) {
          stack[sp++] = n.ref[lane];
        }
      }
    }
    return false;
  }

  // Each level pushes at most kWidth − 1 entries and the binary tree is at most 61 deep
  // (bvh.cpp), so the collapsed tree (depth ≤ 61) never needs more than (kWidth − 1)·61 + 1.
  static constexpr int kStackSize = (kWidth - 1) * 61 + 4;

 private:
  std::vector<WideNode> nodes_;
};

}  // namespace lumiflow::render
