// Packets of coherent rays through the wide BVH (wide_bvh.h): up to 16 rays (camera rays of
// a pixel block) share one traversal (Wald, Slusallek, Benthin & Wagner 2001, "Interactive
// rendering with coherent ray tracing"; with wide nodes as in Wald, Benthin & Boulos 2008).
// Each ray keeps its own slab test: at a node every active ray runs WideRay::hit_lanes, the
// single-ray test, on all kWidth children, so a ray meets exactly the boxes it meets alone.
// What the rays share is the control flow: one descent, one stack, one sort per node for all
// of them. The single-ray traversal waits at every node for node → mask → child; a packet
// runs its rays' tests side by side and pays that chain once.
//
// Which rays take part in a child: each stack entry holds every ray's entry distance into the
// child's box (NaN for a ray that missed it), and a ray is active there while that distance
// is within its own closest hit so far, grown by the slab test's own bound (WideRay::kGrow):
// a box that holds a point at the closest t passes the slab test with t_max = that t, so its
// entry distance is at most float_above(t)·kGrow, and no such box is culled whatever order
// the rays found their hits in. Children are visited by the smallest entry distance of any
// ray first.
//
// Same hits as the single-ray traversal: a ray tests a primitive only in boxes its own slab
// test meets, and no box containing a hit at t ≤ the ray's closest is ever culled
// (the same conservative float bounds), so every primitive at the closest t is tested, in
// whatever order. A leaf test that keeps the smallest t and breaks ties by a fixed rank (or
// reports them, scene_packets.h) therefore gives the single ray's answer, bit for bit.
#pragma once
#include <cmath>
#include <cstdint>
#include <limits>

#include "render/geometry/wide_bvh.h"

namespace lumiflow::render {

// The default packet: 16 rays (a 4 × 4 pixel block). Primary rays into the 100k-triangle
// sphere (BM_PrimaryRayPackets): 26 ms per 500² frame against 28 with 8 and 31 with 4.
inline constexpr int kPacketRays = 16;

// One float per ray of a packet (GCC takes no vector size that depends on a template
// parameter, hence one specialisation per size).
template <int N>
struct PacketLanes;
template <>
struct PacketLanes<4> {
  using Float = float __attribute__((vector_size(16)));
};
template <>
struct PacketLanes<8> {
  using Float = float __attribute__((vector_size(32)));
};
template <>
struct PacketLanes<16> {
  using Float = float __attribute__((vector_size(64)));
};

// Closest hits of rays[0, n), n ≤ N: `leaf(first, count, rays, t_max)` intersects the
// primitives first..first+count−1 with every ray whose bit is set in `rays` and lowers that
// ray's t_max[ray] on a hit; `count` sees every ray's node tests and leaves (so its totals are
// comparable with the single-ray traversal's). A ray that the single-ray traversal refuses
// (traversable() false) takes no part and is never handed to `leaf`.
template <int N, class Leaf, class Count = NoTraversalCount>
void closest_packet(const WideBvh& bvh, const Ray* rays, int n, double t_min, double* t_max, Leaf&& leaf,
                    Count count = {}) {
  using PF = typename PacketLanes<N>::Float;
  const auto& nodes = bvh.nodes();
  if (nodes.empty() || n <= 0) return;
  const float nan = std::numeric_limits<float>::quiet_NaN();

  // Step 1: per-ray constants; the rays that may traverse enter the root.
  WideRay wr[N];
  PF tmax_f;                 // each ray's float_above(t_max), lowered after each leaf
  PF cull_f;                 // tmax_f · kGrow: entries beyond it cannot hold the closest hit
  PF root_t = PF{} + nan;   // −∞ for a ray that takes part: always within its interval
  unsigned live = 0;
  for (int r = 0; r < N; ++r) {
    tmax_f[r] = cull_f[r] = -INFINITY;
    if (r >= n || !traversable(rays[r], t_min, t_max[r])) continue;
    live |= 1u << r;
    wr[r] = WideRay(rays[r]);
    tmax_f[r] = float_above(t_max[r]);
    cull_f[r] = tmax_f[r] * WideRay::kGrow;
    root_t[r] = -INFINITY;
  }
  if (live == 0) return;
  const float tmin_f = float_below(t_min);

  struct Entry {
    PF t;           // each ray's entry distance; NaN: the ray missed this box
    float key;      // the smallest of them: the visiting order
    std::int32_t ref, count;
  };
  Entry stack[WideBvh::kStackSize];
  int sp = 0;
  Entry cur{root_t, 0.0f, 0, 0};
  unsigned active = live;
  for (;;) {
    // Step 2: descend while the entry is an interior node: every active ray tests the
    // children; a child that some ray meets gets each ray's entry distance.
    while (cur.count == 0) {
      const WideNode& node = nodes[static_cast<std::size_t>(cur.ref)];
      alignas(64) float t_near[N][kWidth];
      IntW met_any = IntW{};
      FloatW key = FloatW{} + INFINITY;
      for (int r = 0; r < N; ++r) {
        FloatW t = FloatW{} + nan;
        if (active >> r & 1u) {
          count.node();
          FloatW tr;
          const IntW met = wr[r].hit_lanes(node, tmin_f, tmax_f[r], tr);
          t = met ? tr : t;
          key = (met & (tr < key)) ? tr : key;
          met_any |= met;
        }
        std::memcpy(t_near[r], &t, sizeof t);
      }
      unsigned mask = lane_mask(met_any);
      if (mask == 0) goto pop;
      auto entry = [&](int lane) {
        Entry e;
        for (int r = 0; r < N; ++r) e.t[r] = t_near[r][lane];
        e.key = key[lane];
        e.ref = node.ref[lane];
        e.count = node.count[lane];
        return e;
      };
      // Nearest first (by key), the farther ones on the stack, farthest deepest; the lanes are
      // sorted, and each entry (a ray's worth of distances) is written once, where it goes.
      int order[kWidth];
      int k = 0;
      while (mask != 0) {
        const int lane = __builtin_ctz(mask);
        mask &= mask - 1;
        int j = k++;
        while (j > 0 && key[order[j - 1]] > key[lane]) { order[j] = order[j - 1]; --j; }
        order[j] = lane;
      }
      for (int j = k - 1; j > 0; --j) stack[sp++] = entry(order[j]);
      cur = entry(order[0]);
      active = sign_mask(cur.t <= cull_f);
    }
    // Step 3: a leaf, for the rays that reach it; their closest hits bound what is left.
    for (unsigned m = active; m != 0; m &= m - 1) count.leaf(cur.count);
    leaf(cur.ref, cur.count, active, t_max);
    for (unsigned m = active; m != 0; m &= m - 1) {
      const int r = __builtin_ctz(m);
      tmax_f[r] = float_above(t_max[r]);
      cull_f[r] = tmax_f[r] * WideRay::kGrow;
    }
  pop:
    // Step 4: pop the next entry that some ray still needs (the single ray's cull, per ray).
    for (;;) {
      if (sp == 0) return;
      cur = stack[--sp];
      active = sign_mask(cur.t <= cull_f);
      if (active != 0) break;
    }
  }
}

}  // namespace lumiflow::render
