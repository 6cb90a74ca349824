// Bounding volume hierarchy over primitive boxes, built with the surface area heuristic
// (MacDonald & Booth 1990; binned build as in Wald 2007 and pbrt-v4 §7.3).
//
// Parameters (defaults): max_leaf 2 primitives (4 for triangle meshes), 16 bins per axis,
// traversal/intersection cost ratio 1 (pbrt's). Nodes are stored depth-first: an interior
// node's first child follows it, the second child is at `offset`. The BVH holds only indices
// into the caller's primitives, so the same tree serves spheres, triangles and parallelograms
// mixed. Rays do not traverse this tree: it is collapsed into the wide WideBvh (wide_bvh.h,
// 8 or 4 children).
#pragma once
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "render/view_types.h"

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
  // A node of at most max_leaf primitives becomes a leaf (the SAH also stops, at up to 16,
  // where a split does not pay). 0 picks by kind: Scene::prepare takes kMeshLeaf for a mesh
  // (triangles only: a leaf is one four-lane test, triangle_lanes.h; sphere100k primary rays
  // visit 6.69 nodes instead of 7.39 with leaves of 2) and kMixedLeaf otherwise (primitives
  // tested one by one: leaves of 4 took 6–70 % longer in BM_AccelCrossover, 4 to 64
  // primitives); Bvh::build alone takes kMixedLeaf.
  static constexpr int kMeshLeaf = 4, kMixedLeaf = 2;
  int max_leaf = 0;
  int bins = 16;
  double traversal_cost = 1.0;  // SAH cost of a traversal step, in primitive intersections
};

class Bvh {
 public:
  Bvh() = default;
  void build(const std::vector<Aabb>& boxes, const BvhBuildParams& params = {});
  bool empty() const { return nodes_.empty(); }
  const std::vector<BvhNode>& nodes() const { return nodes_; }
  const std::vector<int>& order() const { return order_; }

 private:
  std::vector<BvhNode> nodes_;
  std::vector<int> order_;
};

}  // namespace lumiflow::render
