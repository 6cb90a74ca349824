// Packets of rays (geometry/wide_packet.h, scene_packets.h) return Scene::intersect's answer
// for every ray, bit for bit: over the shipped scenes (camera rays and random rays), random
// triangle soups (the mesh path, with coincident triangles for ties), random mixed scenes,
// and the 100k-triangle sphere; in full and partial packets of 4, 8 and 16 rays. The packet
// traversal's deterministic counts stay near the single rays' (its order costs little).
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/rng.h"
#include "render/geometry/mesh_gen.h"
#include "render/geometry/scene_packets.h"
#include "render/scene/scene_io.h"

namespace lumiflow::render {
namespace {

Vec3 rnd(Rng& r, double a, double b) { return {r.uniform(a, b), r.uniform(a, b), r.uniform(a, b)}; }

bool same_bits(const Vec3& a, const Vec3& b) {
  for (int k = 0; k < 3; ++k)
    if (std::bit_cast<std::uint64_t>(a[k]) != std::bit_cast<std::uint64_t>(b[k])) return false;
  return true;
}

// Traces `rays` in packets of N (the last one partial) and alone; fails at the first ray
// whose answers differ. Returns the number of hits.
template <int N>
int compare_packets(const Scene& scene, const std::vector<Ray>& rays, double t_min, const std::string& what) {
  const ScenePackets<N> packets(scene);
  int hits = 0;
  for (std::size_t first = 0; first < rays.size(); first += N) {
    const int n = static_cast<int>(std::min<std::size_t>(N, rays.size() - first));
    SurfaceHit ph[N];
    bool pf[N];
    packets.intersect(rays.data() + first, n, t_min, kInfinity, ph, pf);
    for (int r = 0; r < n; ++r) {
      SurfaceHit sh;
      const bool sf = scene.intersect(rays[first + static_cast<std::size_t>(r)], t_min, kInfinity, sh);
      const bool same = pf[r] == sf && (!sf || (std::bit_cast<std::uint64_t>(ph[r].t) == std::bit_cast<std::uint64_t>(sh.t) &&
                                                ph[r].primitive == sh.primitive && ph[r].material == sh.material &&
                                                same_bits(ph[r].p, sh.p) && same_bits(ph[r].n, sh.n)));
      if (!same) {
        ADD_FAILURE() << what << ", packets of " << N << ": ray " << first + static_cast<std::size_t>(r) << " found "
                      << pf[r] << "/" << sf << ", t " << ph[r].t << "/" << sh.t << ", primitive " << ph[r].primitive
                      << "/" << sh.primitive;
        return hits;
      }
      hits += sf;
    }
  }
  return hits;
}

// compare_packets for packets of 4, 8 and 16 rays; all three count the same hits.
int compare_sizes(const Scene& scene, const std::vector<Ray>& rays, double t_min, const std::string& what) {
  const int hits = compare_packets<8>(scene, rays, t_min, what);
  EXPECT_EQ(compare_packets<4>(scene, rays, t_min, what), hits) << what;
  EXPECT_EQ(compare_packets<16>(scene, rays, t_min, what), hits) << what;
  return hits;
}

// The camera rays of a res × res image at pixel corners, in 4 × 2 blocks (whole packets of 8,
// two to a packet of 16, half a block to a packet of 4).
std::vector<Ray> camera_block_rays(const Scene& scene, int res) {
  const Camera cam(scene.camera);
  std::vector<Ray> rays;
  for (int by = 0; by < res; by += 2)
    for (int bx = 0; bx < res; bx += 4)
      for (int y = by; y < std::min(by + 2, res); ++y)
        for (int x = bx; x < std::min(bx + 4, res); ++x) rays.push_back(cam.shoot(double(x) / res, double(y) / res));
  return rays;
}

// Random rays from [−box, box]³: mostly each on its own (incoherent), every fourth packet of
// 16 from one point toward nearby directions (coherent, as shadow rays of a tile).
std::vector<Ray> random_rays(Rng& rng, double box, int count) {
  std::vector<Ray> rays;
  while (static_cast<int>(rays.size()) < count) {
    if (rays.size() / 16 % 4 == 3) {
      const Vec3 o = rnd(rng, -box, box), d = normalize(rnd(rng, -1, 1));
      for (int k = 0; k < 16; ++k) rays.push_back({o, normalize(d + rnd(rng, -0.05, 0.05))});
    } else {
      rays.push_back({rnd(rng, -box, box), normalize(rnd(rng, -1, 1))});
    }
  }
  return rays;
}

Triangle random_triangle(Rng& rng, double box, double edge) {
  const Vec3 c = rnd(rng, -box, box);
  return Triangle::from_vertices(c, c + rnd(rng, -edge, edge), c + rnd(rng, -edge, edge));
}

TEST(Packets, ShippedScenesGiveTheSingleRayHits) {
  const std::filesystem::path dir = std::filesystem::path(LUMIFLOW_SOURCE_DIR) / "experiments/scenes/render";
  int scenes = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const auto& path = entry.path();
    if (path.extension() != ".json" && path.extension() != ".scn") continue;
    if (path.filename() == "scene.schema.json") continue;
    Scene scene = load_scene(path);
    scene.prepare(Accel::Bvh);
    ASSERT_TRUE(scene.uses_bvh()) << path;
    const std::string name = path.filename().string();
    const int camera_hits = compare_sizes(scene, camera_block_rays(scene, 96), 1e-3, name + " camera");
    EXPECT_GT(camera_hits, 0) << name;
    Rng rng(31);
    Aabb box;
    const WideNode& root = scene.bvh().nodes().front();
    for (int l = 0; l < kWidth; ++l)
      if (root.count[l] >= 0)
        for (int a = 0; a < 3; ++a) {
          box.lo[a] = std::min(box.lo[a], double(root.bounds[a][l]));
          box.hi[a] = std::max(box.hi[a], double(root.bounds[3 + a][l]));
        }
    const double extent = max_component(box.hi - box.lo);
    std::vector<Ray> rays = random_rays(rng, 0.6 * extent, 4000);
    for (Ray& r : rays) r.o += 0.5 * (box.lo + box.hi);
    compare_sizes(scene, rays, 1e-6, name + " random");
    ++scenes;
  }
  EXPECT_GE(scenes, 8);
}

// Triangles only (the four-lane leaf path), each one twice with its own material: every hit
// is a tie, which the packet must settle as the scene order does (the first copy).
TEST(Packets, TriangleSoupsWithTiesGiveTheSingleRayHits) {
  Rng rng(37);
  std::vector<Triangle> tris;
  for (int i = 0; i < 3000; ++i) tris.push_back(random_triangle(rng, 4, 0.6));
  Scene soup, twice;
  soup.add_material(Material{});
  for (const Triangle& t : tris) soup.add_triangle(t, 0);
  for (int copy = 0; copy < 2; ++copy)
    for (std::size_t i = 0; i < 400; ++i) {
      twice.add_material(Material{});
      twice.add_triangle(tris[i], static_cast<int>(copy * 400 + i));
    }
  soup.prepare(Accel::Bvh);
  twice.prepare(Accel::Bvh);
  ASSERT_TRUE(ScenePackets<8>(soup).mesh());
  const std::vector<Ray> rays = random_rays(rng, 6, 20000);
  EXPECT_GT(compare_sizes(soup, rays, 1e-9, "soup"), 5000);
  const int tied = compare_sizes(twice, rays, 1e-9, "coincident copies");
  EXPECT_GT(tied, 500);
  // Parallel rays in the plane of a triangle (zero determinant) and rays through its edges.
  std::vector<Ray> edge_rays;
  for (std::size_t i = 0; i < 400; ++i) {
    const Triangle& t = tris[i];
    edge_rays.push_back({t.v0 - t.e1, t.e1});
    edge_rays.push_back({t.v0 + 0.5 * t.e1 + Vec3{0, 0, -3}, Vec3{0, 0, 1}});
    edge_rays.push_back({t.v0 - 3.0 * normalize(t.e2 - t.e1), normalize(t.e2 - t.e1)});
  }
  compare_sizes(twice, edge_rays, 1e-9, "edges and planes");
}

TEST(Packets, MixedScenesGiveTheSingleRayHits) {
  Rng rng(41);
  Scene scene;
  scene.add_material(Material{});
  scene.add_material(Material{});
  for (int i = 0; i < 2000; ++i) {
    const Vec3 c = rnd(rng, -8, 8);
    if (i % 5 == 0) scene.add_sphere({c, rng.uniform(0.05, 0.6)}, 0);
    else if (i % 5 == 1) scene.add_parallelogram(Parallelogram::make(c, rnd(rng, -1, 1), rnd(rng, -1, 1), {0, 0, 1}), 1);
    else scene.add_triangle(random_triangle(rng, 8, 0.8), i % 2);
  }
  scene.prepare(Accel::Bvh);
  ASSERT_FALSE(ScenePackets<8>(scene).mesh());
  EXPECT_GT(compare_sizes(scene, random_rays(rng, 10, 20000), 1e-9, "mixed"), 5000);
  // Without a BVH every ray is traced alone: still the same answers.
  Scene linear = scene;
  linear.prepare(Accel::None);
  compare_packets<8>(linear, random_rays(rng, 10, 500), 1e-9, "linear");
}

// The benchmarks' 100k-triangle sphere from the benchmarks' camera, and rays that no
// traversal may take (NaN, infinite) mixed into packets: they hit nothing, the others as alone.
TEST(Packets, SphereMeshAndUntraversableRays) {
  Scene scene;
  scene.add_material(Material{});
  for (const Triangle& t : uv_sphere({0, 0, 0}, 1.0, 224, 224)) scene.add_triangle(t, 0);
  scene.camera.position = {0, 0, -3};
  scene.camera.look_at = {0, 0, 0};
  scene.prepare(Accel::Bvh);
  std::vector<Ray> rays = camera_block_rays(scene, 200);
  EXPECT_GT(compare_sizes(scene, rays, 1e-3, "sphere100k"), 10000);
  for (std::size_t i = 0; i < rays.size(); i += 7) rays[i].d[i % 3] = i % 2 ? std::nan("") : kInfinity;
  compare_sizes(scene, rays, 1e-3, "sphere100k with untraversable rays");
}

// The packet traversal's counts: a ray of a packet tests the nodes it would test alone, plus
// those it meets before the packet's order (nearest for some ray, not for each) lets it cull
// them; over coherent camera rays that adds little.
TEST(Packets, TraversalCountsStayNearTheSingleRays) {
  Scene scene;
  scene.add_material(Material{});
  for (const Triangle& t : uv_sphere({0, 0, 0}, 1.0, 96, 96)) scene.add_triangle(t, 0);
  scene.camera.position = {0, 0, -3};
  scene.camera.look_at = {0, 0, 0};
  scene.prepare(Accel::Bvh);
  const std::vector<Ray> rays = camera_block_rays(scene, 128);
  TraversalCounts single, packet;
  for (const Ray& r : rays) {
    const TraversalCounts c = scene.traversal_counts(r, 1e-3, kInfinity);
    single.nodes += c.nodes;
    single.leaves += c.leaves;
  }
  const ScenePackets<8> packets(scene);
  for (std::size_t first = 0; first < rays.size(); first += 8) {
    SurfaceHit h[8];
    bool f[8];
    packets.intersect(rays.data() + first, 8, 1e-3, kInfinity, h, f, TraversalCounter{&packet});
  }
  EXPECT_LT(double(packet.nodes), 1.25 * double(single.nodes));
  EXPECT_LT(double(packet.leaves), 1.25 * double(single.leaves));
}

}  // namespace
}  // namespace lumiflow::render
