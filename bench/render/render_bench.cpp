// Render benchmarks: rays per second by kind on NRenderer's Cornell scenes and on a
// generated 100k-triangle sphere, BVH build time, Whitted/path frame times at 1 and 2
// threads, and each "skip" on and off (BVH vs linear loop).
// Counters: rays (deterministic, per iteration) and rays/s (rate).
// Run: build/bin/lumiflow-bench-render [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <memory>

#include "core/parallel.h"
#include "render/geometry/mesh_gen.h"
#include "render/integrators/render.h"
#include "render/sampling/sampling.h"
#include "render/scene/scene_io.h"
#include "camera_blocks.h"
#include "sphere_scene.h"

namespace lumiflow::render {
namespace {

const std::filesystem::path kScenes = std::filesystem::path(LUMIFLOW_SOURCE_DIR) / "experiments/scenes/render";

// Scenes by index: 0 ray_cast_cornel, 1 path_tracing_cornel, 2 whitted_cornell, 3 sphere 100k.
const Scene& scene(int which, Accel accel = Accel::Auto) {
  static std::map<std::pair<int, int>, std::unique_ptr<Scene>> cache;  // benchmark fixtures only
  auto& slot = cache[{which, int(accel)}];
  if (!slot) {
    if (which == 3) {
      slot = std::make_unique<Scene>(sphere_mesh_scene(accel));
    } else {
      const char* names[] = {"ray_cast_cornel.json", "path_tracing_cornel.json", "whitted_cornell.json"};
      slot = std::make_unique<Scene>(load_scene(kScenes / names[which]));
      slot->prepare(accel);
    }
  }
  return *slot;
}
const char* kSceneNames[] = {"ray_cast_cornel", "path_tracing_cornel", "whitted_cornell", "sphere100k"};

// Closest hits of the res × res camera rays (pixel corners); returns the number of hits.
std::int64_t trace_camera_rays(const Scene& s, int res) {
  const Camera cam(s.camera);
  std::int64_t hits = 0;
  for (int y = 0; y < res; ++y)
    for (int x = 0; x < res; ++x) {
      SurfaceHit h;
      hits += s.intersect(cam.shoot(double(x) / res, double(y) / res), 1e-3, kInfinity, h);
    }
  return hits;
}

// The BVH work per camera ray of a res × res image (means): node tests, leaves and primitives.
// Deterministic, so a change to the tree or the traversal shows here apart from timing noise.
void count_traversal(benchmark::State& st, const Scene& s, int res) {
  if (!s.uses_bvh()) return;
  const Camera cam(s.camera);
  TraversalCounts sum;
  for (int y = 0; y < res; ++y)
    for (int x = 0; x < res; ++x) {
      const TraversalCounts c = s.traversal_counts(cam.shoot(double(x) / res, double(y) / res), 1e-3, kInfinity);
      sum.nodes += c.nodes;
      sum.leaves += c.leaves;
      sum.primitives += c.primitives;
    }
  const double rays = double(res) * res;
  st.counters["nodes_visited"] = double(sum.nodes) / rays;
  st.counters["leaves_visited"] = double(sum.leaves) / rays;
  st.counters["primitives_tested"] = double(sum.primitives) / rays;
}

// Primary rays: closest hit of every camera ray of a 500×500 image, one thread.
void BM_PrimaryRays(benchmark::State& st) {
  const Scene& s = scene(int(st.range(0)), Accel(st.range(1)));
  count_traversal(st, s, 500);
  std::int64_t rays = 0, hits = 0;
  for (auto _ : st) {
    hits += trace_camera_rays(s, 500);
    rays += 500 * 500;
  }
  benchmark::DoNotOptimize(hits);
  st.counters["rays"] = benchmark::Counter(250000);
  st.counters["rays/s"] = benchmark::Counter(double(rays), benchmark::Counter::kIsRate);
  st.SetLabel(std::string(kSceneNames[st.range(0)]) + (s.uses_bvh() ? " bvh" : " linear"));
}

// Primary rays as packets (geometry/scene_packets.h): the rays of BM_PrimaryRays in blocks
// of range(1) = 4 (2 × 2), 8 (4 × 2) or 16 (4 × 4) pixels, one thread. Before timing, every
// hit is compared with BM_PrimaryRays' single rays (t, primitive; the benchmark fails where
// one differs). Counters as BM_PrimaryRays' (per ray, summed over the packets' rays).
template <int N>
void primary_ray_packets(benchmark::State& st, const Scene& s) {
  const ScenePackets<N> packets(s);
  const Camera cam(s.camera);
  constexpr int kRes = 500;
  std::vector<SurfaceHit> hit(std::size_t(kRes) * kRes);
  trace_camera_packets<N>(packets, cam, kRes, hit.data());
  for (int y = 0; y < kRes; ++y)
    for (int x = 0; x < kRes; ++x) {
      SurfaceHit h;
      const bool found = s.intersect(cam.shoot(double(x) / kRes, double(y) / kRes), kCameraTMin, kInfinity, h);
      const SurfaceHit& p = hit[std::size_t(y) * kRes + std::size_t(x)];
      if (found != (p.primitive >= 0) || (found && (h.t != p.t || h.primitive != p.primitive))) {
        st.SkipWithError(("pixel " + std::to_string(x) + ", " + std::to_string(y) + ": the packet's hit differs").c_str());
        return;
      }
    }
  if (s.uses_bvh()) {
    TraversalCounts sum;
    camera_blocks<N>(cam, kRes, [&](const Ray* rays, int n, const int*) {
      SurfaceHit h[N];
      bool f[N];
      packets.intersect(rays, n, kCameraTMin, kInfinity, h, f, TraversalCounter{&sum});
    });
    const double rays = double(kRes) * kRes;
    st.counters["nodes_visited"] = double(sum.nodes) / rays;
    st.counters["leaves_visited"] = double(sum.leaves) / rays;
    st.counters["primitives_tested"] = double(sum.primitives) / rays;
  }
  std::int64_t rays = 0, hits = 0;
  for (auto _ : st) {
    hits += trace_camera_packets<N>(packets, cam, kRes);
    rays += kRes * kRes;
  }
  benchmark::DoNotOptimize(hits);
  st.counters["rays"] = benchmark::Counter(250000);
  st.counters["rays/s"] = benchmark::Counter(double(rays), benchmark::Counter::kIsRate);
  st.SetLabel(std::string(kSceneNames[st.range(0)]) + (s.uses_bvh() ? " bvh" : " linear") + ", packets of " +
              std::to_string(N));
}

void BM_PrimaryRayPackets(benchmark::State& st) {
  const Scene& s = scene(int(st.range(0)), Accel::Bvh);
  switch (st.range(1)) {
    case 4: primary_ray_packets<4>(st, s); break;
    case 8: primary_ray_packets<8>(st, s); break;
    case 16: primary_ray_packets<16>(st, s); break;
    default: st.SkipWithError("packets of 4, 8 or 16 rays");
  }
}

// Hit points of the primary rays, for shadow and secondary rays.
std::vector<SurfaceHit> primary_hits(const Scene& s) {
  const Camera cam(s.camera);
  std::vector<SurfaceHit> out;
  for (int y = 0; y < 250; ++y)
    for (int x = 0; x < 250; ++x) {
      SurfaceHit h;
      const Ray r = cam.shoot(x / 250.0, y / 250.0);
      if (s.intersect(r, 1e-3, kInfinity, h)) {
        if (dot(h.n, r.d) > 0) h.n = -h.n;
        out.push_back(h);
      }
    }
  return out;
}

// Shadow rays: any-hit queries from every primary hit to the point light (or the area light centre).
void BM_ShadowRays(benchmark::State& st) {
  const Scene& s = scene(int(st.range(0)), Accel(st.range(1)));
  const auto hits = primary_hits(s);
  const Vec3 light = !s.point_lights.empty() ? s.point_lights[0].position
                                             : s.area_lights[0].shape.corner + 0.5 * (s.area_lights[0].shape.u + s.area_lights[0].shape.v);
  std::int64_t rays = 0, blocked = 0;
  for (auto _ : st) {
    for (const SurfaceHit& h : hits) {
      const Vec3 to = light - h.p;
      const double d = length(to);
      blocked += s.occluded({h.p, to / d}, 1e-3, d);
      ++rays;
    }
  }
  benchmark::DoNotOptimize(blocked);
  st.counters["rays"] = benchmark::Counter(double(hits.size()));
  st.counters["rays/s"] = benchmark::Counter(double(rays), benchmark::Counter::kIsRate);
  st.SetLabel(kSceneNames[st.range(0)]);
}

// Secondary rays: closest hit along a cosine-distributed direction from every primary hit.
void BM_SecondaryRays(benchmark::State& st) {
  const Scene& s = scene(int(st.range(0)), Accel(st.range(1)));
  const auto hits = primary_hits(s);
  std::vector<Ray> rays;
  Rng rng(1);
  for (const SurfaceHit& h : hits) {
    const Onb f(h.n);
    rays.push_back({h.p, f.to_world(sample_cosine_hemisphere(rng.uniform(), rng.uniform()))});
  }
  std::int64_t n = 0, found = 0;
  for (auto _ : st) {
    for (const Ray& r : rays) {
      SurfaceHit h;
      found += s.intersect(r, 1e-3, kInfinity, h);
      ++n;
    }
  }
  benchmark::DoNotOptimize(found);
  st.counters["rays"] = benchmark::Counter(double(rays.size()));
  st.counters["rays/s"] = benchmark::Counter(double(n), benchmark::Counter::kIsRate);
  st.SetLabel(kSceneNames[st.range(0)]);
}

// Where a BVH starts to pay: range(0) primitives (a Cornell-like mix: a third spheres, a
// third parallelograms, a third triangles, random in a unit box seen from outside), range(1)
// the accelerator; 250×250 primary rays, one thread. Scene::prepare's automatic threshold
// (bvh_min_primitives) comes from this crossover.
void BM_AccelCrossover(benchmark::State& st) {
  const int n = int(st.range(0));
  Scene s;
  s.add_material(Material{});
  Rng rng(3);
  auto rnd = [&](double a, double b) { return Vec3{rng.uniform(a, b), rng.uniform(a, b), rng.uniform(a, b)}; };
  for (int i = 0; i < n; ++i) {
    const Vec3 c = rnd(-1, 1);
    if (i % 3 == 0) s.add_sphere({c, rng.uniform(0.05, 0.3)}, 0);
    else if (i % 3 == 1) s.add_parallelogram(Parallelogram::make(c, rnd(-0.4, 0.4), rnd(-0.4, 0.4), {0, 0, 1}), 0);
    else s.add_triangle(Triangle::from_vertices(c, c + rnd(-0.4, 0.4), c + rnd(-0.4, 0.4)), 0);
  }
  s.camera.position = {0, 0, -4};
  s.camera.look_at = {0, 0, 0};
  s.prepare(Accel(st.range(1)));
  std::int64_t rays = 0, hits = 0;
  for (auto _ : st) {
    hits += trace_camera_rays(s, 250);
    rays += 250 * 250;
  }
  benchmark::DoNotOptimize(hits);
  st.counters["rays/s"] = benchmark::Counter(double(rays), benchmark::Counter::kIsRate);
  st.SetLabel(s.uses_bvh() ? "bvh" : "linear");
}

void BM_BvhBuild(benchmark::State& st) {
  const auto tris = uv_sphere({0, 0, 0}, 1.0, 224, 224);
  std::vector<Aabb> boxes;
  for (const Triangle& t : tris) boxes.push_back(t.bounds());
  for (auto _ : st) {
    Bvh b;
    b.build(boxes);
    benchmark::DoNotOptimize(b.nodes().data());
  }
  st.counters["primitives"] = benchmark::Counter(double(boxes.size()));
}

// A whole frame: Whitted on whitted_cornell (depth 50) or path tracing, threads from range(1).
void BM_Frame(benchmark::State& st) {
  const int kind = int(st.range(0));  // 0 Whitted exact, 1 Whitted unweighted (the seed's), 2 path default 4 spp, 3 ray cast
  const int threads = int(st.range(1));
  const Accel accel = Accel(st.range(2));
  const Scene& s = scene(kind == 2 ? 1 : (kind == 3 ? 0 : 2), accel);
  RenderSettings rs;
  rs.width = rs.height = 500;
  if (kind == 1) rs.whitted.variant = WhittedVariant::Unweighted;
  if (kind == 2) { rs.integrator = IntegratorKind::Path; rs.filter = PixelFilter::Box; rs.spp = 4; }
  if (kind == 3) rs.integrator = IntegratorKind::RayCast;
  ThreadScope scope(threads);
  RayCounts rays;
  for (auto _ : st) {
    const RenderOutput o = render(s, rs, 1);
    rays = o.rays;
    benchmark::DoNotOptimize(o.mean.data());
  }
  const char* names[] = {"whitted exact", "whitted unweighted", "path 4spp", "ray cast"};
  st.SetLabel(std::string(names[kind]) + (s.uses_bvh() ? " bvh" : " linear"));
  st.counters["rays"] = benchmark::Counter(double(rays.total()));
  st.counters["primary"] = benchmark::Counter(double(rays.primary));
  st.counters["shadow"] = benchmark::Counter(double(rays.shadow));
  st.counters["secondary"] = benchmark::Counter(double(rays.secondary));
  st.counters["rays/s"] = benchmark::Counter(double(rays.total()) * double(st.iterations()), benchmark::Counter::kIsRate);
}

// Whitted's negligible-weight cut on and off, one thread, 250×250: range(0) scene
// (1 path_tracing_cornel: Lambertian only; 2 whitted_cornell), range(1) variant (0 exact,
// 1 unweighted), range(2) 0 the cut on (min_weight 1e-4, default), 1 off (min_weight 0, exact
// only). The ray counters say what the cut saves; the image is the same up to its bias.
void BM_WhittedSkips(benchmark::State& st) {
  const Scene& s = scene(int(st.range(0)));
  RenderSettings rs;
  rs.width = rs.height = 250;
  if (st.range(1) == 1) rs.whitted.variant = WhittedVariant::Unweighted;
  if (st.range(2) == 1) rs.whitted.min_weight = 0.0;
  ThreadScope scope(1);
  RayCounts rays;
  for (auto _ : st) {
    const RenderOutput o = render(s, rs, 1);
    rays = o.rays;
    benchmark::DoNotOptimize(o.mean.data());
  }
  const char* modes[] = {"weight cut", "no weight cut"};
  st.SetLabel(std::string(kSceneNames[st.range(0)]) + (st.range(1) == 1 ? " unweighted, " : " exact, ") + modes[st.range(2)]);
  st.counters["rays"] = benchmark::Counter(double(rays.total()));
  st.counters["secondary"] = benchmark::Counter(double(rays.secondary));
}
BENCHMARK(BM_WhittedSkips)
    ->Args({1, 0, 0})->Args({1, 1, 0})
    ->Args({2, 0, 0})->Args({2, 0, 1})->Args({2, 1, 0})
    ->ArgNames({"scene", "variant", "no_weight_cut"})->Unit(benchmark::kMillisecond);

constexpr int kAuto = int(Accel::Auto), kBvh = int(Accel::Bvh), kNone = int(Accel::None);

// Single-threaded ray benchmarks report rays per CPU-second (robust on a shared machine);
// the frame benchmarks use wall-clock time (they run 1 or 2 threads).
BENCHMARK(BM_PrimaryRays)
    ->Args({0, kNone})->Args({0, kBvh})->Args({1, kNone})->Args({1, kBvh})->Args({3, kBvh})
    ->ArgNames({"scene", "accel"})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PrimaryRayPackets)
    ->ArgsProduct({{1, 3}, {4, 8, 16}})->ArgNames({"scene", "packet"})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ShadowRays)->Args({0, kAuto})->Args({1, kAuto})->Args({3, kBvh})->ArgNames({"scene", "accel"})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SecondaryRays)->Args({1, kAuto})->Args({2, kAuto})->Args({3, kBvh})->ArgNames({"scene", "accel"})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AccelCrossover)
    ->ArgsProduct({{4, 8, 12, 16, 24, 32, 64}, {kNone, kBvh}})->ArgNames({"primitives", "accel"})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BvhBuild)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Frame)
    ->Args({0, 1, kAuto})->Args({0, 2, kAuto})->Args({0, 2, kNone})
    ->Args({1, 1, kAuto})->Args({1, 2, kAuto})
    ->Args({3, 1, kAuto})->Args({3, 2, kAuto})
    ->Args({2, 1, kAuto})->Args({2, 2, kAuto})
    ->ArgNames({"kind", "threads", "accel"})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace lumiflow::render
