// The image loop shared by all integrators: tiles of 16×16 pixels in parallel
// (core/parallel.h, dynamic schedule), one counter-seeded stream per pixel and sample
// (Rng(seed, {pixel, sample})), per-pixel running mean and variance (Welford).
// The result depends only on (seed, pixel, sample), so 1 and 2 threads give the same bits.
#pragma once
#include <cstdint>
#include <vector>

#include "core/image.h"
#include "core/parallel.h"
#include "core/rng.h"
#include "core/vec.h"

namespace lumiflow::render {

// Rays traced, by kind (deterministic counters for benchmarks and experiments).
struct RayCounts {
  std::int64_t primary = 0;    // camera rays
  std::int64_t shadow = 0;     // visibility rays towards lights
  std::int64_t secondary = 0;  // reflected, refracted and scattered rays
  std::int64_t total() const { return primary + shadow + secondary; }
  RayCounts& operator+=(const RayCounts& o) {
    primary += o.primary;
    shadow += o.shadow;
    secondary += o.secondary;
    return *this;
  }
};

struct RenderOutput {
  Image mean;              // linear radiance, 3 channels, row 0 at the top
  Image variance_of_mean;  // per-pixel variance of the mean (0 for one sample)
  RayCounts rays;
};

// sample(x, y, s, rng, counts) returns the radiance estimate of sample s of pixel (x, y);
// y = 0 is the top row.
template <class F>
RenderOutput render_image(int width, int height, int spp, std::uint64_t seed, F&& sample, int tile = 16) {
  // Every value is written below, by the thread that renders its tile.
  RenderOutput out{Image(width, height, 3, Image::Uninitialized{}), Image(width, height, 3, Image::Uninitialized{}), {}};
  const int tx = (width + tile - 1) / tile, ty = (height + tile - 1) / tile;
  std::vector<RayCounts> counts(static_cast<std::size_t>(tx) * static_cast<std::size_t>(ty));
  parallel_for_dynamic(static_cast<std::ptrdiff_t>(tx) * ty, [&](std::ptrdiff_t t) {
    // Counted in a local and stored once per tile: neighbouring tiles' counters share a
    // cache line, and incrementing them in place from two threads serialises the cores.
    RayCounts c;
    const int x0 = static_cast<int>(t % tx) * tile, y0 = static_cast<int>(t / tx) * tile;
    for (int y = y0; y < std::min(y0 + tile, height); ++y) {
      for (int x = x0; x < std::min(x0 + tile, width); ++x) {
        const auto pixel = static_cast<std::uint64_t>(y) * static_cast<std::uint64_t>(width) + static_cast<std::uint64_t>(x);
        Vec3 mean{0.0, 0.0, 0.0}, m2{0.0, 0.0, 0.0};
        for (int s = 0; s < spp; ++s) {
          Rng rng(seed, {pixel, static_cast<std::uint64_t>(s)});
          const Vec3 L = sample(x, y, s, rng, c);
          const Vec3 d = L - mean;
          mean += d / static_cast<double>(s + 1);
          m2 += d * (L - mean);
        }
        for (int ch = 0; ch < 3; ++ch) {
          out.mean.at(x, y, ch) = static_cast<float>(mean[ch]);
          out.variance_of_mean.at(x, y, ch) =
              spp > 1 ? static_cast<float>(m2[ch] / (static_cast<double>(spp - 1) * spp)) : 0.0f;
        }
      }
    }
    counts[static_cast<std::size_t>(t)] = c;
  });
  for (const RayCounts& c : counts) out.rays += c;
  return out;
}

}  // namespace lumiflow::render
