#include "render/integrators/render.h"

#include <cmath>
#include <string>

#include "render/limits.h"

namespace lumiflow::render {

void RenderSettings::read(ParamReader& r) {
  r.get_enum("integrator", integrator,
             {{"ray_cast", IntegratorKind::RayCast}, {"whitted", IntegratorKind::Whitted}, {"path", IntegratorKind::Path}});
  r.get_in("width", width, 0, kMaxImageSide).get_in("height", height, 0, kMaxImageSide);  // 0: the scene's
  r.get_in("spp", spp, 1, kMaxSamplesPerPixel);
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
  r.get_in("max_depth", depth, 0, kMaxDepth);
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
  r.get_in("bvh_min_primitives", bvh_min_primitives, 0, 1 << 30);
}

void check_whitted_tree(const ParamReader& r, const WhittedParams& p, const Scene& scene) {
  if (p.variant != WhittedVariant::Exact || p.max_depth <= kMaxWhittedLevelLog2) return;
  bool dielectric = false, weights_shrink = true;
  for (const Primitive& prim : scene.primitives) {
    const Material& m = scene.materials[static_cast<std::size_t>(prim.material)];
    dielectric |= m.kind == MaterialKind::Dielectric;
    const Vec3& factor = m.kind == MaterialKind::Dielectric ? m.tint
                         : m.kind == MaterialKind::Conductor ? m.reflect
                         : m.specular;
    weights_shrink &= m.kind == MaterialKind::Lambertian || max_component(factor) <= 1.0;
  }
  if (!dielectric) return;  // one branch per hit: the depth alone bounds the tree
  const double min_weight = std::ldexp(1.0, -kMaxWhittedLevelLog2);
  if (weights_shrink && p.min_weight >= min_weight) return;
  const std::string depth = std::to_string(p.max_depth), cap = std::to_string(kMaxWhittedLevelLog2);
  if (!weights_shrink)
    throw r.fail(r.pointer_of("max_depth"),
                 "expected max_depth <= " + cap + " for this scene, got " + depth +
                     ": it has a dielectric, whose every hit splits into a reflected and a refracted ray, and a "
                     "reflectance or tint above 1, so min_weight cannot prune the ray tree (up to 2^" + depth +
                     " rays in its deepest level)");
  throw r.fail(r.pointer_of("min_weight"),
               "expected min_weight >= " + describe_json(Json(min_weight)) + " (2^-" + cap + ") with max_depth " +
                   depth + ", got " + describe_json(Json(p.min_weight)) +
                   ": the scene has a dielectric, whose every hit splits into a reflected and a refracted ray, so "
                   "without pruning the deepest level of the ray tree may hold up to 2^" + depth +
                   " rays (or use max_depth <= " + cap + ")");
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
