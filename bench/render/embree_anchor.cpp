// The live speed anchor: the rays of BM_PrimaryRays/scene:3 (closest hit of the 500 × 500
// camera rays at pixel corners, t from 1e-3, into the 100k-triangle sphere, one thread, each ray
// made from the camera as it is traced) traced by Embree 3 and by lumiflow, both halves in every
// iteration (which goes first alternates), so that their ratio is measured side by side and
// tracked in every run:
//   lumiflow_over_embree  lumiflow time / Embree time (the tracked ratio)
//   embree_ms, lumiflow_ms  each half per iteration
//   rays, hits            deterministic; before timing, every ray's hit or miss is compared
//                         and the benchmark fails where the two disagree
// Embree: one device with one thread, default scene and build quality, the triangles as a float
// triangle soup (the vertices lumiflow's triangles have), rtcIntersect1 per ray with FTZ/DAZ on
// (Embree's advice; the mode is restored before the lumiflow half, which runs in double).
// Built only where Embree 3 is installed (bench/render/CMakeLists.txt).
#include <benchmark/benchmark.h>
#include <embree3/rtcore.h>
#include <pmmintrin.h>
#include <xmmintrin.h>

#include <chrono>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "render/view_types.h"
#include "sphere_scene.h"

namespace lumiflow::render {
namespace {

constexpr int kRes = 500;        // as BM_PrimaryRays
constexpr double kTMin = 1e-3;   // as trace_camera_rays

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

  bool intersect(const Ray& r, RTCIntersectContext& ctx) const {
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

void BM_PrimaryRaysEmbreeAnchor(benchmark::State& st) {
  static const Scene scene = sphere_mesh_scene(Accel::Bvh);  // as BM_PrimaryRays/scene:3/accel:1
  static const EmbreeSphere embree;
  const Camera cam(scene.camera);

  std::vector<char> hit_e(std::size_t(kRes) * kRes), hit_l(hit_e.size());
  const std::int64_t hits = lumiflow_rays(scene, cam, &hit_l);
  embree_rays(embree, cam, &hit_e);
  std::int64_t disagree = 0;
  for (std::size_t i = 0; i < hit_e.size(); ++i) disagree += hit_e[i] != hit_l[i];
  if (disagree != 0) {
    st.SkipWithError((std::to_string(disagree) + " rays hit in one tracer and miss in the other").c_str());
    return;
  }

  using Clock = std::chrono::steady_clock;
  double t_embree = 0, t_lumiflow = 0;
  std::int64_t check = 0, n = 0;
  for (auto _ : st) {
    for (int half = 0; half < 2; ++half) {
      const bool embree_half = (half == 0) == (n % 2 == 0);
      const auto t0 = Clock::now();
      check += embree_half ? embree_rays(embree, cam) : lumiflow_rays(scene, cam);
      const double dt = std::chrono::duration<double>(Clock::now() - t0).count();
      (embree_half ? t_embree : t_lumiflow) += dt;
    }
    ++n;
  }
  benchmark::DoNotOptimize(check);
  st.counters["rays"] = double(hit_e.size());
  st.counters["hits"] = double(hits);
  st.counters["embree_ms"] = 1e3 * t_embree / double(n);
  st.counters["lumiflow_ms"] = 1e3 * t_lumiflow / double(n);
  st.counters["lumiflow_over_embree"] = t_lumiflow / t_embree;
  st.SetLabel("Embree " + std::to_string(RTC_VERSION_MAJOR) + "." + std::to_string(RTC_VERSION_MINOR) + "." +
              std::to_string(RTC_VERSION_PATCH) + " against lumiflow, sphere100k");
}
BENCHMARK(BM_PrimaryRaysEmbreeAnchor)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace lumiflow::render
