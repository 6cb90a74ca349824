// The camera rays of the primary-ray benchmarks (res × res rays at pixel corners, t from
// 1e-3) in blocks of N pixels (2 × 2, 4 × 2 or 4 × 4), each block made as it is traced and
// handed over as one packet; and their closest hits through ScenePackets.
#pragma once
#include <cstdint>

#include "render/geometry/scene_packets.h"

namespace lumiflow::render {

inline constexpr double kCameraTMin = 1e-3;

template <int N>
struct CameraBlock {
  static constexpr int kWide = N == 4 ? 2 : 4, kHigh = N / kWide;
};

// trace(rays, n, pixels): rays[0, n) of one block, pixels[i] the index y · res + x of ray i.
template <int N, class Trace>
void camera_blocks(const Camera& cam, int res, Trace&& trace) {
  constexpr int bw = CameraBlock<N>::kWide, bh = CameraBlock<N>::kHigh;
  Ray rays[N];
  int pixels[N];
  for (int by = 0; by < res; by += bh)
    for (int bx = 0; bx < res; bx += bw) {
      int n = 0;
      for (int y = by; y < by + bh && y < res; ++y)
        for (int x = bx; x < bx + bw && x < res; ++x) {
          rays[n] = cam.shoot(double(x) / res, double(y) / res);
          pixels[n++] = y * res + x;
        }
      trace(rays, n, pixels);
    }
}

// Closest hits of the camera rays traced as packets; returns the number of hits, and with
// `hit` the hit of each pixel (SurfaceHit::primitive −1 where none).
template <int N>
std::int64_t trace_camera_packets(const ScenePackets<N>& packets, const Camera& cam, int res,
                                  SurfaceHit* hit = nullptr) {
  std::int64_t hits = 0;
  camera_blocks<N>(cam, res, [&](const Ray* rays, int n, const int* pixels) {
    SurfaceHit h[N];
    bool found[N];
    packets.intersect(rays, n, kCameraTMin, kInfinity, h, found);
    for (int i = 0; i < n; ++i) {
      hits += found[i];
      if (hit) hit[pixels[i]] = found[i] ? h[i] : SurfaceHit{};
    }
  });
  return hits;
}

}  // namespace lumiflow::render
