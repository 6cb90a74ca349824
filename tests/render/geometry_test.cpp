// Closed-form intersection oracles and BVH = brute force.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <functional>

#include "core/rng.h"
#include "render/geometry/bvh.h"
#include "render/geometry/shapes.h"
#include "render/geometry/triangle_lanes.h"
#include "render/scene/scene.h"

namespace lumiflow::render {
namespace {

TEST(Sphere, OutsideInsideTangentBehind) {
  const Sphere s{{0.0, 0.0, 0.0}, 1.0};
  EXPECT_DOUBLE_EQ(intersect_sphere(s, {{0, 0, -5}, {0, 0, 1}}, 0.0, kInfinity), 4.0);   // outside: near root
  EXPECT_DOUBLE_EQ(intersect_sphere(s, {{0, 0, 0}, {0, 0, 1}}, 0.0, kInfinity), 1.0);    // inside: far root
  EXPECT_DOUBLE_EQ(intersect_sphere(s, {{-5, 1, 0}, {1, 0, 0}}, 0.0, kInfinity), 5.0);   // tangent
  EXPECT_LT(intersect_sphere(s, {{0, 0, 5}, {0, 0, 1}}, 0.0, kInfinity), 0.0);           // behind
  EXPECT_LT(intersect_sphere(s, {{-5, 1.0001, 0}, {1, 0, 0}}, 0.0, kInfinity), 0.0);     // just misses
  EXPECT_LT(intersect_sphere(s, {{0, 0, -5}, {0, 0, 1}}, 0.0, 3.9), 0.0);                // beyond t_max
  // Off-axis: o = (0.6, 0, −5) → t = 5 − √(1 − 0.36) = 4.2.
  EXPECT_NEAR(intersect_sphere(s, {{0.6, 0, -5}, {0, 0, 1}}, 0.0, kInfinity), 4.2, 1e-14);
  // An unnormalised direction scales t.
  EXPECT_DOUBLE_EQ(intersect_sphere(s, {{0, 0, -5}, {0, 0, 2}}, 0.0, kInfinity), 2.0);
}

TEST(Triangle, InsideOutsideBothSidesParallel) {
  const Triangle t = Triangle::from_vertices({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  EXPECT_NEAR(length(t.normal - Vec3{0, 0, 1}), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(intersect_triangle(t, {{0.25, 0.25, -1}, {0, 0, 1}}, 0.0, kInfinity), 1.0);
  EXPECT_DOUBLE_EQ(intersect_triangle(t, {{0.25, 0.25, 2}, {0, 0, -1}}, 0.0, kInfinity), 2.0);  // two-sided
  EXPECT_LT(intersect_triangle(t, {{0.75, 0.75, -1}, {0, 0, 1}}, 0.0, kInfinity), 0.0);         // outside
  EXPECT_LT(intersect_triangle(t, {{0.25, 0.25, -1}, {0, 0, -1}}, 0.0, kInfinity), 0.0);        // behind
  EXPECT_LT(intersect_triangle(t, {{0.25, 0.25, -1}, {1, 0, 0}}, 0.0, kInfinity), 0.0);         // parallel
  // Oblique: from (0, 0, −1) towards (0.2, 0.3, 0) → t = 1 along the unnormalised direction.
  EXPECT_NEAR(intersect_triangle(t, {{0, 0, -1}, {0.2, 0.3, 1}}, 0.0, kInfinity), 1.0, 1e-15);
}

TEST(Parallelogram, InsideOutsideBothSides) {
  const Parallelogram p = Parallelogram::make({0, 0, 0}, {2, 0, 0}, {0, 3, 0}, {0, 0, -1});
  EXPECT_NEAR(length(p.normal - Vec3{0, 0, -1}), 0.0, 1e-15);  // the scene's normal is kept
  EXPECT_DOUBLE_EQ(p.area(), 6.0);
  EXPECT_DOUBLE_EQ(intersect_parallelogram(p, {{1.9, 2.9, -2}, {0, 0, 1}}, 0.0, kInfinity), 2.0);
  EXPECT_DOUBLE_EQ(intersect_parallelogram(p, {{1.0, 1.0, 3}, {0, 0, -1}}, 0.0, kInfinity), 3.0);
  EXPECT_LT(intersect_parallelogram(p, {{2.1, 1, -2}, {0, 0, 1}}, 0.0, kInfinity), 0.0);
  EXPECT_LT(intersect_parallelogram(p, {{1, -0.1, -2}, {0, 0, 1}}, 0.0, kInfinity), 0.0);
  EXPECT_LT(intersect_parallelogram(p, {{1, 1, -2}, {0, 0, -1}}, 0.0, kInfinity), 0.0);  // behind
  // A sheared parallelogram: corner + a u + b v with u = (1,0,0), v = (1,1,0).
  const Parallelogram s = Parallelogram::make({0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 0, 1});
  EXPECT_GT(intersect_parallelogram(s, {{1.9, 0.95, 1}, {0, 0, -1}}, 0.0, kInfinity), 0.0);
  EXPECT_LT(intersect_parallelogram(s, {{0.1, 0.9, 1}, {0, 0, -1}}, 0.0, kInfinity), 0.0);
}

Vec3 rnd(Rng& r, double a, double b) { return {r.uniform(a, b), r.uniform(a, b), r.uniform(a, b)}; }

// A triangle with its first vertex in [−box, box]³ and the other two within ±edge of it.
Triangle random_triangle(Rng& rng, double box, double edge) {
  const Vec3 c = rnd(rng, -box, box);
  return Triangle::from_vertices(c, c + rnd(rng, -edge, edge), c + rnd(rng, -edge, edge));
}

// Prepares `scene` twice, with the linear loop and with the BVH, casts `rays` random rays
// (origins in [−box, box]³) at both and checks that they agree: hit or miss, t bit for bit
// (the same primitive functions), normal, material, and occlusion over a random distance.
// `on_hit` sees each hit for checks of the caller's own. Returns the number of hits.
int compare_with_brute_force(const Scene& scene, Rng& rng, double box,
                             const std::function<void(const SurfaceHit&)>& on_hit = {}, int rays = 20000) {
  Scene brute = scene, fast = scene;
  brute.prepare(Accel::None);
  fast.prepare(Accel::Bvh);
  EXPECT_FALSE(brute.uses_bvh());
  EXPECT_TRUE(fast.uses_bvh());
  int hits = 0;
  for (int i = 0; i < rays; ++i) {
    const Ray r{rnd(rng, -box, box), normalize(rnd(rng, -1, 1))};
    SurfaceHit a, b;
    const bool ha = brute.intersect(r, 1e-9, kInfinity, a), hb = fast.intersect(r, 1e-9, kInfinity, b);
    const double t_max = rng.uniform(0.0, 8.0);
    const bool oa = brute.occluded(r, 1e-9, t_max), ob = fast.occluded(r, 1e-9, t_max);
    if (ha != hb || oa != ob || (ha && (a.t != b.t || !(a.n == b.n) || a.material != b.material))) {
      ADD_FAILURE() << "ray " << i << ": hit " << ha << "/" << hb << ", t " << a.t << "/" << b.t << ", material "
                    << a.material << "/" << b.material << ", occluded " << oa << "/" << ob;
      return hits;
    }
    if (!ha) continue;
    ++hits;
    if (on_hit) on_hit(a);
  }
  return hits;
}

TEST(Bvh, ClosestAndAnyHitsEqualBruteForce) {
  Rng rng(5);
  Scene scene;
  scene.add_material(Material{});
  for (int i = 0; i < 3000; ++i) {
    const Vec3 c = rnd(rng, -10, 10);
    if (i % 10 == 0) scene.add_sphere({c, rng.uniform(0.05, 0.5)}, 0);
    else if (i % 10 == 1) scene.add_parallelogram(Parallelogram::make(c, rnd(rng, -1, 1), rnd(rng, -1, 1), {0, 0, 1}), 0);
    else scene.add_triangle(Triangle::from_vertices(c, c + rnd(rng, -0.7, 0.7), c + rnd(rng, -0.7, 0.7)), 0);
  }
  EXPECT_GT(compare_with_brute_force(scene, rng, 12), 5000);
}

// The four-lane test returns what the scalar test returns, bit for bit, hit or miss: random
// rays at random triangles, rays parallel to them (zero determinant), t bounds that cut hits
// off, and the last triangles, whose lanes past the end read the zero padding (no hit).
TEST(TriangleLanes, EqualsTheScalarTestBitForBit) {
  Rng rng(21);
  std::vector<Triangle> tris;
  for (int i = 0; i < 2000; ++i) tris.push_back(random_triangle(rng, 1, 1));
  TriangleSoA soa;
  soa.assign(tris);
  const int n = static_cast<int>(tris.size());
  int hits = 0, parallel = 0, padding = 0;
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < 20; ++k) {
      Ray r{rnd(rng, -3, 3), normalize(rnd(rng, -1, 1))};
      if (k % 2 == 1) {  // aimed at one of the four triangles, near and across its edges
        const Triangle& t = tris[static_cast<std::size_t>(std::min(n - 1, i + k / 2 % 4))];
        const double u = rng.uniform(-0.1, 1.1), v = rng.uniform(-0.1, 1.1 - u);
        r.d = normalize(t.v0 + u * t.e1 + v * t.e2 - r.o);
      }
      if (k == 0) {  // in the plane of triangle i: det = 0 in lane 0
        const Triangle& t = tris[static_cast<std::size_t>(i)];
        r = {t.v0 - t.e1, t.e1};
        ++parallel;
      }
      const double t_max = k % 3 == 0 ? rng.uniform(0.0, 4.0) : kInfinity;
      double lanes[4];
      intersect_triangles<Double4>(soa, i, r, 1e-9, t_max, lanes);
      for (int l = 0; l < 4; ++l) {
        if (i + l >= n) {  // the padding
          EXPECT_EQ(lanes[l], -1.0);
          ++padding;
          continue;
        }
        const double scalar = intersect_triangle(tris[static_cast<std::size_t>(i + l)], r, 1e-9, t_max);
        ASSERT_EQ(std::bit_cast<std::uint64_t>(scalar > 0.0 ? scalar : -1.0), std::bit_cast<std::uint64_t>(lanes[l]))
            << "triangle " << i + l << " ray " << k;
        hits += scalar > 0.0;
      }
    }
  }
  EXPECT_GT(hits, 8000);
  EXPECT_GT(parallel, 1000);
  EXPECT_EQ(padding, 20 * 6);
}

// A triangle-only scene takes the mesh path (four-lane leaf tests): still the brute-force hits
// and occlusions.
TEST(Bvh, MeshHitsEqualBruteForce) {
  Rng rng(17);
  Scene scene;
  scene.add_material(Material{});
  for (int i = 0; i < 5000; ++i) scene.add_triangle(random_triangle(rng, 4, 0.5), 0);
  EXPECT_GT(compare_with_brute_force(scene, rng, 6), 5000);
}

// The traversal counts: none without a BVH; with one, every query tests the root, a hit
// needs a leaf and a primitive, a leaf holds at most 16 primitives (the SAH builder's cap), and
// a ray that misses the mesh's box tests only the root. The leaf size goes by kind: the mesh's
// leaves (kMeshLeaf) hold more triangles on average than those of the same triangles with a
// sphere added (kMixedLeaf).
TEST(Bvh, TraversalCountsAreConsistent) {
  Rng rng(19);
  Scene scene;
  scene.add_material(Material{});
  for (int i = 0; i < 3000; ++i) scene.add_triangle(random_triangle(rng, 2, 0.3), 0);
  Scene linear = scene;
  linear.prepare(Accel::None);
  scene.prepare(Accel::Bvh);
  int hits = 0;
  for (int i = 0; i < 2000; ++i) {
    const Ray r{rnd(rng, -3, 3), normalize(rnd(rng, -1, 1))};
    const TraversalCounts none = linear.traversal_counts(r, 1e-9, kInfinity);
    EXPECT_EQ(none.nodes + none.leaves + none.primitives, 0);
    const TraversalCounts c = scene.traversal_counts(r, 1e-9, kInfinity);
    SurfaceHit h;
    const bool hit = scene.intersect(r, 1e-9, kInfinity, h);
    EXPECT_GE(c.nodes, 1);
    EXPECT_GE(c.primitives, c.leaves);
    EXPECT_LE(c.primitives, c.leaves * 16);
    if (hit) {
      EXPECT_GE(c.leaves, 1);
      ++hits;
    }
  }
  EXPECT_GT(hits, 500);
  TraversalCounts mesh_total, mixed_total;
  Scene mixed = linear;
  mixed.add_sphere({{0, 0, 0}, 0.5}, 0);
  mixed.prepare(Accel::Bvh);
  for (int i = 0; i < 2000; ++i) {
    const Ray r{rnd(rng, -3, 3), normalize(rnd(rng, -1, 1))};
    const TraversalCounts c = scene.traversal_counts(r, 1e-9, kInfinity), m = mixed.traversal_counts(r, 1e-9, kInfinity);
    mesh_total.leaves += c.leaves;
    mesh_total.primitives += c.primitives;
    mixed_total.leaves += m.leaves;
    mixed_total.primitives += m.primitives;
  }
  const double mesh_per_leaf = double(mesh_total.primitives) / double(mesh_total.leaves);
  const double mixed_per_leaf = double(mixed_total.primitives) / double(mixed_total.leaves);
  EXPECT_GT(mesh_per_leaf, mixed_per_leaf + 0.5) << mesh_per_leaf << " against " << mixed_per_leaf;
  const TraversalCounts away = scene.traversal_counts({{10, 10, 10}, {0, 0, 1}}, 1e-9, kInfinity);
  EXPECT_EQ(away.nodes, 1);
  EXPECT_EQ(away.leaves, 0);
}

// Coincident primitives (the same triangle twice, with different materials) hit at exactly
// the same t: the BVH must report the one first in the scene, as the linear loop does,
// whatever order its traversal meets them in.
TEST(Bvh, TiesGoToThePrimitiveFirstInTheScene) {
  Rng rng(11);
  std::vector<Triangle> tris;
  for (int i = 0; i < 400; ++i) tris.push_back(random_triangle(rng, 5, 1));
  Scene scene;
  int material = 0;
  for (int copy = 0; copy < 2; ++copy)
    for (const Triangle& t : tris) {
      scene.add_material(Material{});
      scene.add_triangle(t, material++);
    }
  const int hits = compare_with_brute_force(scene, rng, 7, [](const SurfaceHit& h) {
    ASSERT_LT(h.material, 400);  // the first copy
  });
  EXPECT_GT(hits, 2000);
}

TEST(Bvh, AutoBuildsOnlyWhenItPays) {
  Scene one;
  one.add_material(Material{});
  one.add_sphere({{0, 0, 0}, 1.0}, 0);
  one.prepare();
  EXPECT_FALSE(one.uses_bvh());  // one object: no acceleration structure
  Scene many = one;
  for (int i = 0; i < 15; ++i) many.add_sphere({{3.0 * i, 0, 0}, 1.0}, 0);
  many.prepare();
  EXPECT_TRUE(many.uses_bvh());
  SurfaceHit h;
  ASSERT_TRUE(many.intersect({{-5, 0, 0}, {1, 0, 0}}, 0.0, kInfinity, h));
  EXPECT_DOUBLE_EQ(h.t, 4.0);
  EXPECT_NEAR(length(h.n - Vec3{-1, 0, 0}), 0.0, 1e-15);
}

TEST(Bvh, SahTreeIsValid) {
  Rng rng(9);
  std::vector<Aabb> boxes(1000);
  for (auto& b : boxes) {
    const Vec3 c = rnd(rng, 0, 100);
    b.expand(c);
    b.expand(c + rnd(rng, 0, 2));
  }
  Bvh bvh;
  bvh.build(boxes);
  // Every primitive appears once, and every leaf's box contains its primitives.
  std::vector<int> seen(boxes.size(), 0);
  for (int i : bvh.order()) ++seen[static_cast<std::size_t>(i)];
  for (int s : seen) EXPECT_EQ(s, 1);
  for (const BvhNode& n : bvh.nodes()) {
    if (!n.leaf()) continue;
    EXPECT_LE(n.count, 16);
    for (int k = 0; k < n.count; ++k) {
      const Aabb& b = boxes[static_cast<std::size_t>(bvh.order()[static_cast<std::size_t>(n.offset + k)])];
      for (int a = 0; a < 3; ++a) {
        EXPECT_LE(n.box.lo[a], b.lo[a]);
        EXPECT_GE(n.box.hi[a], b.hi[a]);
      }
    }
  }
}

}  // namespace
}  // namespace lumiflow::render
