// One image of a scene with a chosen integrator: camera rays per pixel filter, the tile
// loop, ray counters.
//
// Parameters (defaults), read by RenderSettings::read:
//   integrator  "ray_cast" | "whitted" | "path" ("whitted")
//   width, height  pixels (0: the scene camera's, NRenderer default 500×500)
//   spp         samples per pixel (1)
//   filter      "corner": NRenderer's shoot(j/W, i/H), no jitter (ray cast, Whitted)
//               "box": uniform over the pixel, shoot((j+ξ)/W, (i+ξ)/H)
//               "nrenderer": SimplePathTracing's jitter ξ ∈ [−1, 1]² around the corner
//               default: "corner" for ray_cast/whitted, "box" for path (the seed path
//               variant defaults to "nrenderer")
//   whitted_variant "exact"|"seed", max_depth (whitted 50, path 4), min_weight 1e-4,
//   path_variant "default"|"seed", sampler "cosine"|"uniform" (seed: uniform),
//   nee (seed: false), mis (true), t_min, roulette, roulette_stop_p, roulette_q, roulette_min_depth,
//   accel "auto"|"bvh"|"none", bvh_min_primitives 16 (scene.h: the measured crossover)
// Limits (limits.h): width, height ≤ 65,536; spp ≤ 2^20; max_depth ≤ 10,000; the Whitted
// ray-tree bound of check_whitted_tree once the scene is known.
#pragma once
#include <cstdint>
#include <string>

#include "core/param_reader.h"
#include "render/integrators/integrators.h"

namespace lumiflow::render {

enum class IntegratorKind { RayCast, Whitted, Path };
enum class PixelFilter { Corner, Box, NRenderer };

struct RenderSettings {
  IntegratorKind integrator = IntegratorKind::Whitted;
  int width = 0, height = 0;
  int spp = 1;
  PixelFilter filter = PixelFilter::Corner;
  WhittedParams whitted;
  PathParams path;
  Accel accel = Accel::Auto;
  int bvh_min_primitives = 16;

  // Reads the keys above from `r` (does not call finish()).
  void read(ParamReader& r);
  // The image size for `scene` (0 takes the scene camera's).
  int width_for(const Scene& scene) const { return width > 0 ? width : scene.camera.width; }
  int height_for(const Scene& scene) const { return height > 0 ? height : scene.camera.height; }
};

// Refuses, naming min_weight, an exact Whitted setting whose ray tree could grow
// exponentially with the depth in this scene: every dielectric hit splits in two, so a level
// may hold 2^depth rays unless min_weight prunes them (at most 1/min_weight per level while
// every reflectance and tint is ≤ 1). Allowed: at most 2^kMaxWhittedLevelLog2 (limits.h)
// rays per level.
void check_whitted_tree(const ParamReader& r, const WhittedParams& p, const Scene& scene);

RenderOutput render(const Scene& scene, const RenderSettings& s, std::uint64_t seed);

// Reads width and height (pixels, 0: the scene camera's), each at most kMaxImageSide.
void read_image_size(ParamReader& r, int& width, int& height);

// Selects a path tracer variant with its defaults of the other path keys (seed: uniform
// sampler, no next-event estimation, t_min 1e-6), which keys read after it may override.
void set_path_variant(PathParams& p, PathVariant variant);

}  // namespace lumiflow::render
