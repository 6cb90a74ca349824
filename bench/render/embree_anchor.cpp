// The live speed anchor: the same rays into the 100k-triangle sphere traced by Embree 3 and by
// lumiflow, one thread, every tracer once in every iteration (which goes first rotates), so
// that their ratios are measured side by side and tracked in every run.
//   BM_PrimaryRaysEmbreeAnchor: the rays of BM_PrimaryRays/scene:3 (closest hit of the
//     500 × 500 camera rays at pixel corners, t from 1e-3, each ray made from the camera as it
//     is traced); lumiflow traces them alone and as packets of kPacketRays (4 × 4 blocks,
//     geometry/scene_packets.h).
//   BM_IncoherentRaysEmbreeAnchor/direction:0|1: one cosine-distributed ray (fixed seed) from
//     every hit point of those camera rays, about the normal facing the camera (0: out of the
//     sphere, as a bounce off a convex object; every ray escapes) or about the opposite one
//     (1: into it; every ray crosses the sphere and hits its far side), t from 1e-3.
// Counters:
//   lumiflow_over_embree  lumiflow's single-ray time / Embree's (the tracked ratio)
//   packets_over_embree   (primary rays) the packets' time / Embree's
//   packet_speedup        (primary rays) lumiflow's single-ray time / its packets' time
//   embree_ms, lumiflow_ms, packets_ms  each tracer per iteration
//   rays, hits            deterministic; before timing, every ray's hit or miss is compared
//                         (and, for the incoherent rays, t, within what Embree's single
//                         precision allows) and the benchmark fails where two disagree
//   embree_leaks          (rays into the sphere) rays Embree lets through the closed mesh
//                         where lumiflow hits it
//   nodes_visited, leaves_visited, primitives_tested  (incoherent rays) lumiflow's BVH work
//                         per ray, deterministic
// Embree: one device with one thread, default scene and build quality, the triangles as a float
// triangle soup (the vertices lumiflow's triangles have), rtcIntersect1 per ray with FTZ/DAZ on
// (Embree's advice; the mode is restored before the lumiflow half, which runs in double).
// Built only where Embree 3 is installed (bench/render/CMakeLists.txt).
#include <benchmark/benchmark.h>
#include <embree3/rtcore.h>
#include <pmmintrin.h>
#include <xmmintrin.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "camera_blocks.h"
#include "core/rng.h"
#include "render/sampling/sampling.h"
#include "render/view_types.h"
#include "sphere_scene.h"

namespace lumiflow::render {
namespace {

constexpr int kRes = 500;                // as BM_PrimaryRays
constexpr double kTMin = kCameraTMin;    // as trace_camera_rays

class EmbreeSphere {
 public:
  EmbreeSphere() {
    device_ = rtcNewDevice("threads=1");
    if (!device_) throw std::runtime_error("rtcNewDevice failed");
    scene_ = rtcNewScene(device_);
    const auto tris = uv_sphere({0, 0, 0}, 1.0, 224, 224);
    RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), 3 * tris.size()));
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                               3 * sizeof(unsigned), tris.size()));
    for (std::size_t i = 0; i < tris.size(); ++i) {
      const Vec3 p[3] = {tris[i].v0, tris[i].v0 + tris[i].e1, tris[i].v0 + tris[i].e2};
      for (int k = 0; k < 3; ++k) {
        for (int a = 0; a < 3; ++a) v[9 * i + 3 * k + a] = static_cast<float>(p[k][a]);
        idx[3 * i + k] = static_cast<unsigned>(3 * i + k);
      }
    }
    rtcCommitGeometry(g);
    rtcAttachGeometry(scene_, g);
    rtcReleaseGeometry(g);
    rtcCommitScene(scene_);
  }
  ~EmbreeSphere() {
    rtcReleaseScene(scene_);
    rtcReleaseDevice(device_);
  }
  EmbreeSphere(const EmbreeSphere&) = delete;
  EmbreeSphere& operator=(const EmbreeSphere&) = delete;

  // Whether the ray hits, and then its t in `t`.
  bool intersect(const Ray& r, RTCIntersectContext& ctx, float* t = nullptr) const {
    RTCRayHit rh;
    rh.ray.org_x = static_cast<float>(r.o[0]);
    rh.ray.org_y = static_cast<float>(r.o[1]);
    rh.ray.org_z = static_cast<float>(r.o[2]);
    rh.ray.dir_x = static_cast<float>(r.d[0]);
    rh.ray.dir_y = static_cast<float>(r.d[1]);
    rh.ray.dir_z = static_cast<float>(r.d[2]);
    rh.ray.tnear = static_cast<float>(kTMin);
    rh.ray.tfar = std::numeric_limits<float>::infinity();
    rh.ray.time = 0.0f;
    rh.ray.mask = ~0u;
    rh.ray.id = 0;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene_, &ctx, &rh);
    if (t) *t = rh.ray.tfar;
    return rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
  }

 private:
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
};

// FTZ/DAZ on for the Embree half, the previous mode back afterwards.
class FlushDenormals {
 public:
  FlushDenormals() : saved_(_mm_getcsr()) {
    _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
    _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
  }
  ~FlushDenormals() { _mm_setcsr(saved_); }
  FlushDenormals(const FlushDenormals&) = delete;
  FlushDenormals& operator=(const FlushDenormals&) = delete;

 private:
  unsigned saved_;
};

// The camera rays of trace_camera_rays (render_bench.cpp), each handed to `trace` as it is
// made; hit[i] records whether ray i found a surface, where asked.
template <class Trace>
std::int64_t camera_rays(const Camera& cam, Trace&& trace, std::vector<char>* hit = nullptr) {
  std::int64_t hits = 0;
  for (int y = 0; y < kRes; ++y)
    for (int x = 0; x < kRes; ++x) {
      const bool h = trace(cam.shoot(double(x) / kRes, double(y) / kRes));
      hits += h;
      if (hit) (*hit)[std::size_t(y) * kRes + std::size_t(x)] = h;
    }
  return hits;
}

std::int64_t embree_rays(const EmbreeSphere& e, const Camera& cam, std::vector<char>* hit = nullptr) {
  const FlushDenormals ftz;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  return camera_rays(cam, [&](const Ray& r) { return e.intersect(r, ctx); }, hit);
}

std::int64_t lumiflow_rays(const Scene& s, const Camera& cam, std::vector<char>* hit = nullptr) {
  return camera_rays(cam, [&](const Ray& r) {
    SurfaceHit h;
    return s.intersect(r, kTMin, kInfinity, h);
  }, hit);
}

// The camera rays as packets (camera_blocks.h); with `hit`, whether each pixel's ray hit.
std::int64_t packet_rays(const ScenePackets<kPacketRays>& p, const Camera& cam, std::vector<char>* hit = nullptr) {
  if (!hit) return trace_camera_packets(p, cam, kRes);
  std::vector<SurfaceHit> hits(hit->size());
  const std::int64_t n = trace_camera_packets(p, cam, kRes, hits.data());
  for (std::size_t i = 0; i < hits.size(); ++i) (*hit)[i] = hits[i].primitive >= 0;
  return n;
}

// The ray sets of the incoherent anchor: the same rays for both tracers.
std::int64_t embree_list(const EmbreeSphere& e, const std::vector<Ray>& rays, std::vector<float>* t = nullptr) {
  const FlushDenormals ftz;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  std::int64_t hits = 0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    float ti = -1.0f;
    const bool h = e.intersect(rays[i], ctx, &ti);
    hits += h;
    if (t) (*t)[i] = h ? ti : -1.0f;
  }
  return hits;
}

// t[i] (−1: no hit) and, where asked, cos[i] = |d · n| at the hit.
std::int64_t lumiflow_list(const Scene& s, const std::vector<Ray>& rays, std::vector<double>* t = nullptr,
                           std::vector<double>* cos = nullptr) {
  std::int64_t hits = 0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    SurfaceHit h;
    const bool found = s.intersect(rays[i], kTMin, kInfinity, h);
    hits += found;
    if (t) (*t)[i] = found ? h.t : -1.0;
    if (cos) (*cos)[i] = found ? std::fabs(dot(rays[i].d, h.n)) : 1.0;
  }
  return hits;
}

// Runs every tracer once per iteration, the first one rotating, and returns each one's mean
// seconds per iteration.
std::vector<double> time_rotated(benchmark::State& st, const std::vector<std::function<std::int64_t()>>& tracers) {
  using Clock = std::chrono::steady_clock;
  std::vector<double> total(tracers.size(), 0.0);
  std::int64_t check = 0, n = 0;
  for (auto _ : st) {
    for (std::size_t k = 0; k < tracers.size(); ++k) {
      const std::size_t which = (k + std::size_t(n)) % tracers.size();
      const auto t0 = Clock::now();
      check += tracers[which]();
      total[which] += std::chrono::duration<double>(Clock::now() - t0).count();
    }
    ++n;
  }
  benchmark::DoNotOptimize(check);
  for (double& t : total) t /= double(n);
  return total;
}

std::string embree_label(const char* what) {
  return "Embree " + std::to_string(RTC_VERSION_MAJOR) + "." + std::to_string(RTC_VERSION_MINOR) + "." +
         std::to_string(RTC_VERSION_PATCH) + " against lumiflow, sphere100k, " + what;
}

const Scene& anchor_scene() {
  static const Scene scene = sphere_mesh_scene(Accel::Bvh);  // as BM_PrimaryRays/scene:3/accel:1
  return scene;
}
const EmbreeSphere& anchor_embree() {
  static const EmbreeSphere embree;
  return embree;
}

void BM_PrimaryRaysEmbreeAnchor(benchmark::State& st) {
  const Scene& scene = anchor_scene();
  const EmbreeSphere& embree = anchor_embree();
  const ScenePackets<kPacketRays> packets(scene);
  const Camera cam(scene.camera);

  std::vector<char> hit_e(std::size_t(kRes) * kRes), hit_l(hit_e.size()), hit_p(hit_e.size());
  const std::int64_t hits = lumiflow_rays(scene, cam, &hit_l);
  embree_rays(embree, cam, &hit_e);
  packet_rays(packets, cam, &hit_p);
  std::int64_t disagree = 0, packet_disagree = 0;
  for (std::size_t i = 0; i < hit_e.size(); ++i) {
    disagree += hit_e[i] != hit_l[i];
    packet_disagree += hit_p[i] != hit_l[i];
  }
  if (disagree != 0 || packet_disagree != 0) {
    st.SkipWithError((std::to_string(disagree) + " rays hit in one tracer and miss in the other, " +
                      std::to_string(packet_disagree) + " differ between packets and single rays").c_str());
    return;
  }
  const std::vector<double> t = time_rotated(st, {[&] { return embree_rays(embree, cam); },
                                                  [&] { return lumiflow_rays(scene, cam); },
                                                  [&] { return packet_rays(packets, cam); }});
  st.counters["rays"] = double(hit_e.size());
  st.counters["hits"] = double(hits);
  st.counters["embree_ms"] = 1e3 * t[0];
  st.counters["lumiflow_ms"] = 1e3 * t[1];
  st.counters["packets_ms"] = 1e3 * t[2];
  st.counters["lumiflow_over_embree"] = t[1] / t[0];
  st.counters["packets_over_embree"] = t[2] / t[0];
  st.counters["packet_speedup"] = t[1] / t[2];
  st.SetLabel(embree_label("camera rays"));
}
BENCHMARK(BM_PrimaryRaysEmbreeAnchor)->Unit(benchmark::kMillisecond);

// One cosine-distributed ray from every camera-ray hit (counter-seeded: Rng(7, {pixel})).
std::vector<Ray> incoherent_rays(const Scene& scene, bool inward) {
  const Camera cam(scene.camera);
  std::vector<Ray> rays;
  for (int y = 0; y < kRes; ++y)
    for (int x = 0; x < kRes; ++x) {
      const Ray r = cam.shoot(double(x) / kRes, double(y) / kRes);
      SurfaceHit h;
      if (!scene.intersect(r, kTMin, kInfinity, h)) continue;
      Vec3 n = dot(h.n, r.d) > 0 ? -h.n : h.n;  // facing the camera: out of the sphere
      if (inward) n = -n;
      Rng rng(7, {std::uint64_t(y) * kRes + std::uint64_t(x)});
      const Onb f(n);
      rays.push_back({h.p, f.to_world(sample_cosine_hemisphere(rng.uniform(), rng.uniform()))});
    }
  return rays;
}

void BM_IncoherentRaysEmbreeAnchor(benchmark::State& st) {
  const Scene& scene = anchor_scene();
  const EmbreeSphere& embree = anchor_embree();
  const bool inward = st.range(0) == 1;
  const std::vector<Ray> rays = incoherent_rays(scene, inward);

  std::vector<float> t_e(rays.size());
  std::vector<double> t_l(rays.size()), cos_l(rays.size());
  const std::int64_t hits = lumiflow_list(scene, rays, &t_l, &cos_l);
  embree_list(embree, rays, &t_e);
  // Hit or miss the same, and t within 1e-4 relative plus what single precision allows along a
  // ray that meets the surface at a grazing angle: the origin and the vertices rounded to
  // float move the hit by up to ~1e-7 across the surface, 1e-7/|d · n| along the ray.
  // Into the closed sphere every ray must hit: a ray Embree lets through (between two
  // triangles, in single precision) while lumiflow hits is counted (embree_leaks), not failed.
  std::int64_t disagree = 0, leaks = 0;
  std::string first;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    if (inward && t_e[i] < 0 && t_l[i] >= 0) {
      ++leaks;
      continue;
    }
    const double tolerance = 1e-4 * std::fabs(t_l[i]) + 1e-6 / std::max(cos_l[i], 1e-6);
    const bool differ = (t_e[i] >= 0) != (t_l[i] >= 0) || std::fabs(double(t_e[i]) - t_l[i]) > tolerance;
    if (differ && disagree++ < 3)
      first += " ray " + std::to_string(i) + ": t " + std::to_string(t_e[i]) + " / " + std::to_string(t_l[i]) +
               ", |d.n| " + std::to_string(cos_l[i]) + ";";
  }
  if (disagree != 0) {
    st.SkipWithError((std::to_string(disagree) + " rays differ between the tracers (hit or t):" + first).c_str());
    return;
  }
  TraversalCounts work;  // lumiflow's BVH work per ray, as BM_PrimaryRays counts it
  for (const Ray& r : rays) {
    const TraversalCounts c = scene.traversal_counts(r, kTMin, kInfinity);
    work.nodes += c.nodes;
    work.leaves += c.leaves;
    work.primitives += c.primitives;
  }
  const std::vector<double> t = time_rotated(st, {[&] { return embree_list(embree, rays); },
                                                  [&] { return lumiflow_list(scene, rays); }});
  st.counters["nodes_visited"] = double(work.nodes) / double(rays.size());
  st.counters["leaves_visited"] = double(work.leaves) / double(rays.size());
  st.counters["primitives_tested"] = double(work.primitives) / double(rays.size());
  st.counters["rays"] = double(rays.size());
  st.counters["hits"] = double(hits);
  st.counters["embree_leaks"] = double(leaks);
  st.counters["embree_ms"] = 1e3 * t[0];
  st.counters["lumiflow_ms"] = 1e3 * t[1];
  st.counters["lumiflow_over_embree"] = t[1] / t[0];
  st.SetLabel(embree_label(inward ? "cosine rays into the sphere" : "cosine rays out of the sphere"));
}
BENCHMARK(BM_IncoherentRaysEmbreeAnchor)->Arg(0)->Arg(1)->ArgName("direction")->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace lumiflow::render
