#include "render/geometry/bvh.h"
#include "render/geometry/wide_bvh.h"

#include <algorithm>
#include <stdexcept>

namespace lumiflow::render {
namespace {

struct Builder {
  const std::vector<Aabb>& boxes;
  std::vector<Vec3> centres;
  BvhBuildParams params;
  std::vector<BvhNode>& nodes;
  std::vector<int>& order;
  int depth_limit = 60;  // the traversal stack holds 64 entries

  int make_leaf(int begin, int end, const Aabb& box) {
    BvhNode leaf;
    leaf.box = NodeBox::from(box);
    leaf.offset = begin;
    leaf.count = end - begin;
    nodes.push_back(leaf);
    return static_cast<int>(nodes.size()) - 1;
  }

  // Builds the subtree of order[begin, end) and returns its node index.
  int build(int begin, int end, int depth) {
    // Step 1: bounds of the primitives and of their centres.
    Aabb box, cbox;
    for (int i = begin; i < end; ++i) {
      box.expand(boxes[static_cast<std::size_t>(order[static_cast<std::size_t>(i)])]);
      cbox.expand(centres[static_cast<std::size_t>(order[static_cast<std::size_t>(i)])]);
    }
    const int n = end - begin;
    if (n <= params.max_leaf || depth >= depth_limit) return make_leaf(begin, end, box);

    // Step 2: SAH over binned centroids on the widest centroid axis.
    const Vec3 extent = cbox.hi - cbox.lo;
    int axis = 0;
    if (extent[1] > extent[axis]) axis = 1;
    if (extent[2] > extent[axis]) axis = 2;
    if (extent[axis] <= 0.0) return make_leaf(begin, end, box);  // all centres coincide

    const int nb = params.bins;
    std::vector<Aabb> bin_box(static_cast<std::size_t>(nb));
    std::vector<int> bin_count(static_cast<std::size_t>(nb), 0);
    auto bin_of = [&](int prim) {
      const double f = (centres[static_cast<std::size_t>(prim)][axis] - cbox.lo[axis]) / extent[axis];
      return std::clamp(static_cast<int>(f * nb), 0, nb - 1);
    };
    for (int i = begin; i < end; ++i) {
      const int prim = order[static_cast<std::size_t>(i)];
      const auto b = static_cast<std::size_t>(bin_of(prim));
      bin_box[b].expand(boxes[static_cast<std::size_t>(prim)]);
      ++bin_count[b];
    }
    // Sweep from the right, then from the left, for the cost of each of the nb−1 splits.
    std::vector<double> right_cost(static_cast<std::size_t>(nb), 0.0);
    Aabb acc;
    int cnt = 0;
    for (int b = nb - 1; b > 0; --b) {
      acc.expand(bin_box[static_cast<std::size_t>(b)]);
      cnt += bin_count[static_cast<std::size_t>(b)];
      right_cost[static_cast<std::size_t>(b)] = cnt * acc.surface_area();
    }
    acc = Aabb{};
    cnt = 0;
    int best = -1;
    double best_cost = kInfinity;
    for (int b = 0; b < nb - 1; ++b) {
      acc.expand(bin_box[static_cast<std::size_t>(b)]);
      cnt += bin_count[static_cast<std::size_t>(b)];
      const double cost = cnt * acc.surface_area() + right_cost[static_cast<std::size_t>(b + 1)];
      if (cnt > 0 && cnt < n && cost < best_cost) { best_cost = cost; best = b; }
    }
    // Cost model: traversal + Σ (area ratio × count) intersections; a leaf costs n.
    const double split_cost = params.traversal_cost + best_cost / box.surface_area();
    if (best < 0 || (split_cost >= n && n <= 16)) return make_leaf(begin, end, box);

    // Step 3: partition around the chosen bin boundary and recurse.
    auto* first = order.data() + begin;
    auto* mid = std::partition(first, order.data() + end, [&](int prim) { return bin_of(prim) <= best; });
    const int m = static_cast<int>(mid - order.data());
    const int self = static_cast<int>(nodes.size());
    nodes.push_back(BvhNode{});
    nodes[static_cast<std::size_t>(self)].box = NodeBox::from(box);
    nodes[static_cast<std::size_t>(self)].count = -axis;
    build(begin, m, depth + 1);
    const int second = build(m, end, depth + 1);
    nodes[static_cast<std::size_t>(self)].offset = second;
    return self;
  }
};

}  // namespace

void Bvh::build(const std::vector<Aabb>& boxes, const BvhBuildParams& requested) {
  if (requested.max_leaf < 0 || requested.bins < 2)
    throw std::invalid_argument("BVH: max_leaf >= 0 (0: by primitive kind) and bins >= 2");
  BvhBuildParams params = requested;
  if (params.max_leaf == 0) params.max_leaf = BvhBuildParams::kMixedLeaf;
  nodes_.clear();
  order_.resize(boxes.size());
  for (std::size_t i = 0; i < boxes.size(); ++i) order_[i] = static_cast<int>(i);
  if (boxes.empty()) return;
  nodes_.reserve(2 * boxes.size() / static_cast<std::size_t>(params.max_leaf) + 1);
  Builder b{boxes, {}, params, nodes_, order_};
  b.centres.reserve(boxes.size());
  for (const auto& box : boxes) b.centres.push_back(box.centre());
  b.build(0, static_cast<int>(boxes.size()), 0);
}

}  // namespace lumiflow::render

// ---- The wide collapse (wide_bvh.h) ----
namespace lumiflow::render {
namespace {

double box_area(const NodeBox& b) {
  const double ex = double(b.hi[0]) - b.lo[0], ey = double(b.hi[1]) - b.lo[1], ez = double(b.hi[2]) - b.lo[2];
  return 2.0 * (ex * ey + ey * ez + ez * ex);
}

struct Collapser {
  const std::vector<BvhNode>& bin;
  std::vector<WideNode>& wide;

  // Writes the wide node for the children of binary interior node `b` (or for the single
  // leaf `b` at the root) and returns its index.
  int collapse(int b) {
    // Step 1: open the largest interior child until kWidth children (or only leaves) remain.
    int kids[kWidth];
    int k = 0;
    const BvhNode& n = bin[static_cast<std::size_t>(b)];
    if (n.leaf()) {
      kids[k++] = b;
    } else {
      kids[k++] = b + 1;
      kids[k++] = n.offset;
    }
    while (k < kWidth) {
      int best = -1;
      double best_area = -1.0;
      for (int i = 0; i < k; ++i) {
        const BvhNode& c = bin[static_cast<std::size_t>(kids[i])];
        if (!c.leaf() && box_area(c.box) > best_area) { best_area = box_area(c.box); best = i; }
      }
      if (best < 0) break;
      const int opened = kids[best];
      kids[best] = opened + 1;
      kids[k++] = bin[static_cast<std::size_t>(opened)].offset;
    }
    // Step 2: fill the slots; interior children recurse after this node is placed.
    const int self = static_cast<int>(wide.size());
    wide.emplace_back();
    for (int i = 0; i < kWidth; ++i) {
      WideNode& w = wide[static_cast<std::size_t>(self)];
      if (i >= k) {
        for (int a = 0; a < 3; ++a) { w.bounds[a][i] = INFINITY; w.bounds[3 + a][i] = -INFINITY; }
        w.ref[i] = 0;
        w.count[i] = -1;
        continue;
      }
      const BvhNode& c = bin[static_cast<std::size_t>(kids[i])];
      for (int a = 0; a < 3; ++a) { w.bounds[a][i] = c.box.lo[a]; w.bounds[3 + a][i] = c.box.hi[a]; }
      if (c.leaf()) {
        w.ref[i] = c.offset;
        w.count[i] = c.count;
      } else {
        const int child = collapse(kids[i]);  // may reallocate `wide`
        wide[static_cast<std::size_t>(self)].ref[i] = child;
        wide[static_cast<std::size_t>(self)].count[i] = 0;
      }
    }
    return self;
  }
};

}  // namespace

void WideBvh::build(const Bvh& binary) {
  nodes_.clear();
  if (binary.empty()) return;
  nodes_.reserve(binary.nodes().size() / 2 + 1);
  Collapser{binary.nodes(), nodes_}.collapse(0);
}

}  // namespace lumiflow::render
