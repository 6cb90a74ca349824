// Helpers shared by the render solver drivers: scene loading with the chosen acceleration,
// wall-clock timing, image statistics.
#pragma once
#include <chrono>
#include <cmath>
#include <filesystem>
#include <string>

#include "core/image.h"
#include "harness/solver.h"
#include "render/integrators/render.h"
#include "render/scene/scene_io.h"

namespace lumiflow::render {

class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

inline Scene load_prepared(const std::filesystem::path& file, const RenderSettings& s, bool comma_quirk = true) {
  SceneLoadOptions o;
  o.nrenderer_comma_quirk = comma_quirk;
  Scene scene = load_scene(file, o);
  scene.prepare(s.accel, s.bvh_min_primitives);
  return scene;
}

inline double image_mean(const Image& im) {
  double m = 0;
  for (float v : im.values()) m += v;
  return im.empty() ? 0.0 : m / static_cast<double>(im.size());
}

// Root mean square difference over all channels.
inline double rmse(const Image& a, const Image& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double d = double(a.data()[i]) - double(b.data()[i]);
    s += d * d;
  }
  return std::sqrt(s / static_cast<double>(a.size()));
}

// Fraction of pixels that are black (all channels 0) in `im` but not in `ref`.
inline double new_black_fraction(const Image& im, const Image& ref) {
  std::size_t n = 0;
  for (int y = 0; y < im.height(); ++y)
    for (int x = 0; x < im.width(); ++x) {
      bool black = true, ref_black = true;
      for (int c = 0; c < im.channels(); ++c) {
        black &= im.at(x, y, c) == 0.0f;
        ref_black &= ref.at(x, y, c) == 0.0f;
      }
      n += black && !ref_black;
    }
  return static_cast<double>(n) / (static_cast<double>(im.width()) * im.height());
}

inline void ray_metrics(harness::CaseOutputs& out, const RayCounts& r, const std::string& prefix = "") {
  out.metric(prefix + "rays_primary", static_cast<double>(r.primary));
  out.metric(prefix + "rays_shadow", static_cast<double>(r.shadow));
  out.metric(prefix + "rays_secondary", static_cast<double>(r.secondary));
  out.metric(prefix + "rays_total", static_cast<double>(r.total()));
}

}  // namespace lumiflow::render
