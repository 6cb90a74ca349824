#include "render/integrators/render.h"

namespace lumiflow::render {

void RenderSettings::read(ParamReader& r) {
  r.get_enum("integrator", integrator,
             {{"ray_cast", IntegratorKind::RayCast}, {"whitted", IntegratorKind::Whitted}, {"path", IntegratorKind::Path}});
  r.get("width", width).get("height", height).get("spp", spp);
  r.check("width", width >= 0, "a pixel count (0: the scene's)");
  r.check("height", height >= 0, "a pixel count (0: the scene's)");
  r.check("spp", spp >= 1, "at least one sample per pixel");
  r.get_enum("whitted_variant", whitted.variant, {{"exact", WhittedVariant::Exact}, {"seed", WhittedVariant::Seed}});
  r.get_enum("path_variant", path.variant, {{"default", PathVariant::Default}, {"seed", PathVariant::Seed}});
  const bool seed_path = path.variant == PathVariant::Seed;
  if (seed_path) {
    path.sampler = HemisphereSampler::Uniform;
    path.nee = false;
    path.t_min = 1e-6;
  }
  filter = integrator == IntegratorKind::Path ? (seed_path ? PixelFilter::NRenderer : PixelFilter::Box)
                                              : PixelFilter::Corner;
  r.get_enum("filter", filter, {{"corner", PixelFilter::Corner}, {"box", PixelFilter::Box}, {"nrenderer", PixelFilter::NRenderer}});
  int depth = integrator == IntegratorKind::Path ? path.max_depth : whitted.max_depth;
  r.get("max_depth", depth);
  r.check("max_depth", depth >= 0, "a depth >= 0");
  whitted.max_depth = path.max_depth = depth;
  r.get("min_weight", whitted.min_weight);
  r.get("feature_skips", whitted.feature_skips);
  r.check("min_weight", whitted.min_weight >= 0, "a weight >= 0");
  r.get_enum("sampler", path.sampler, {{"cosine", HemisphereSampler::Cosine}, {"uniform", HemisphereSampler::Uniform}});
  r.get("nee", path.nee).get("mis", path.mis);
  double t_min = integrator == IntegratorKind::Path ? path.t_min : whitted.t_min;
  r.get("t_min", t_min);
  r.check("t_min", t_min >= 0, "a distance >= 0");
  path.t_min = whitted.t_min = t_min;
  RouletteParams rr;
  rr.read(r, "");
  whitted.roulette = path.roulette = rr;
  r.get_enum("accel", accel, {{"auto", Accel::Auto}, {"bvh", Accel::Bvh}, {"none", Accel::None}});
  r.get("bvh_min_primitives", bvh_min_primitives);
}

RenderOutput render(const Scene& scene, const RenderSettings& s, std::uint64_t seed) {
  CameraDesc cd = scene.camera;
  if (s.width > 0) cd.width = s.width;
  if (s.height > 0) cd.height = s.height;
  const Camera cam(cd);
  const int W = cd.width, H = cd.height;
  auto camera_ray = [&](int x, int y, Rng& rng) {
    const int i = H - 1 - y;  // NRenderer's row i counts from the bottom
    double sx = 0.0, sy = 0.0;
    switch (s.filter) {
      case PixelFilter::Corner: break;
      case PixelFilter::Box: sx = rng.uniform(); sy = rng.uniform(); break;
      case PixelFilter::NRenderer: sx = rng.uniform(-1.0, 1.0); sy = rng.uniform(-1.0, 1.0); break;
    }
    return cam.shoot((x + sx) / W, (i + sy) / H);
  };
  switch (s.integrator) {
    case IntegratorKind::RayCast:
      return render_image(W, H, s.spp, seed, [&](int x, int y, int, Rng& rng, RayCounts& c) {
        return ray_cast_radiance(scene, camera_ray(x, y, rng), c);
      });
    case IntegratorKind::Whitted:
      return render_image(W, H, s.spp, seed, [&](int x, int y, int, Rng& rng, RayCounts& c) {
        return whitted_radiance(scene, camera_ray(x, y, rng), s.whitted, rng, c);
      });
    case IntegratorKind::Path:
      return render_image(W, H, s.spp, seed, [&](int x, int y, int, Rng& rng, RayCounts& c) {
        return path_radiance(scene, camera_ray(x, y, rng), s.path, rng, c);
      });
  }
  return {};
}

}  // namespace lumiflow::render
