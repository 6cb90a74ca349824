// Bounding volume hierarchy over primitive boxes, built with the surface area heuristic
// (MacDonald & Booth 1990; binned build as in Wald 2007 and pbrt-v4 §7.3).
//
// Parameters (defaults): max_leaf 4 primitives, 16 bins per axis, traversal/intersection
// cost ratio 1 (pbrt's). Nodes are stored depth-first: an interior node's first child
// follows it, the second child is at `offset`. The BVH holds only indices; the caller
// intersects its own primitives through a callback, so the same tree serves spheres,
// triangles and parallelograms mixed.
#pragma once
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "render/geometry/ray.h"

namespace lumiflow::render {

// A node's box in single precision, rounded outwards so that it still contains the exact
// (double) box: half the memory per node (32 bytes, two nodes per cache line).
struct NodeBox {
  float lo[3], hi[3];
  static NodeBox from(const Aabb& b) {
    NodeBox n;
    for (int a = 0; a < 3; ++a) {
      float lo = static_cast<float>(b.lo[a]), hi = static_cast<float>(b.hi[a]);
      if (static_cast<double>(lo) > b.lo[a]) lo = std::nextafter(lo, -std::numeric_limits<float>::infinity());
      if (static_cast<double>(hi) < b.hi[a]) hi = std::nextafter(hi, std::numeric_limits<float>::infinity());
      n.lo[a] = lo;
      n.hi[a] = hi;
    }
    return n;
  }
};

struct BvhNode {
  NodeBox box;
  std::int32_t offset = 0;  // leaf: first index into order(); interior: second child
  std::int32_t count = 0;   // > 0: leaf with that many primitives; ≤ 0: interior, split axis −count
  bool leaf() const { return count > 0; }
  int axis() const { return -count; }
};

struct BvhBuildParams {
  int max_leaf = 4;
  int bins = 16;
};

// Ray data precomputed once per traversal for the slab tests.
struct RaySlabs {
  Vec3 inv, o_inv;
  int neg[3];
  explicit RaySlabs(const Ray& r) {
    for (int a = 0; a < 3; ++a) {
      inv[a] = 1.0 / r.d[a];
      o_inv[a] = r.o[a] * inv[a];
      neg[a] = inv[a] < 0.0;
    }
  }
  // Kay–Kajiya slabs with the near/far planes chosen by the direction's signs.
  bool hit(const NodeBox& b, double t_min, double t_max) const {
    const float* planes[2] = {b.lo, b.hi};
    for (int a = 0; a < 3; ++a) {
      const double t0 = static_cast<double>(planes[neg[a]][a]) * inv[a] - o_inv[a];
      const double t1 = static_cast<double>(planes[1 - neg[a]][a]) * inv[a] - o_inv[a];
      // NaN (0 · ∞ on a slab face) keeps the previous bound.
      t_min = t0 > t_min ? t0 : t_min;
      t_max = t1 < t_max ? t1 : t_max;
    }
    return t_min <= t_max;
  }
};

class Bvh {
 public:
  Bvh() = default;
  void build(const std::vector<Aabb>& boxes, const BvhBuildParams& params = {});
  bool empty() const { return nodes_.empty(); }
  const std::vector<BvhNode>& nodes() const { return nodes_; }
  const std::vector<int>& order() const { return order_; }
  // After the caller has stored its primitives in order() order: leaves then index them
  // directly (contiguous memory in traversal order).
  void set_identity_order() {
    for (std::size_t i = 0; i < order_.size(); ++i) order_[i] = static_cast<int>(i);
  }

  // Closest hit: `hit(prim, t_max)` intersects primitive `prim` and lowers t_max on a hit.
  // The near child (by the ray's sign on the split axis) is visited first so that t_max
  // shrinks early; a popped node is tested against the current t_max. (Testing both
  // children at the parent measured slower here: bench/render, sphere100k.)
  template <class F>
  void closest(const Ray& r, double t_min, double& t_max, F&& hit) const {
    if (nodes_.empty()) return;
    const RaySlabs slabs(r);
    int stack[64];
    int sp = 0, node = 0;
    for (;;) {
      const BvhNode& n = nodes_[static_cast<std::size_t>(node)];
      if (slabs.hit(n.box, t_min, t_max)) {
        if (n.leaf()) {
          for (int i = 0; i < n.count; ++i) hit(order_[static_cast<std::size_t>(n.offset + i)], t_max);
        } else {
          if (slabs.neg[n.axis()]) { stack[sp++] = node + 1; node = n.offset; }
          else { stack[sp++] = n.offset; node = node + 1; }
          continue;
        }
      }
      if (sp == 0) break;
      node = stack[--sp];
    }
  }

  // Any hit: `hit(prim)` returns true when primitive `prim` blocks the ray.
  template <class F>
  bool any(const Ray& r, double t_min, double t_max, F&& hit) const {
    if (nodes_.empty()) return false;
    const RaySlabs slabs(r);
    int stack[64];
    int sp = 0, node = 0;
    for (;;) {
      const BvhNode& n = nodes_[static_cast<std::size_t>(node)];
      if (slabs.hit(n.box, t_min, t_max)) {
        if (n.leaf()) {
          for (int i = 0; i < n.count; ++i)
            if (hit(order_[static_cast<std::size_t>(n.offset + i)])) return true;
        } else {
          stack[sp++] = n.offset;
          node = node + 1;
          continue;
        }
      }
      if (sp == 0) break;
      node = stack[--sp];
    }
    return false;
  }

 private:
  std::vector<BvhNode> nodes_;
  std::vector<int> order_;
};

}  // namespace lumiflow::render
