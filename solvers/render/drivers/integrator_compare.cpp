// Solver "integrator_compare": ray cast, Whitted and the two path tracers on NRenderer's
// scenes, with the error of each against its own converged reference.
//
// Parameters: kIntegratorCompareDocs below and width, height (render.h); types, defaults and
// bounds: docs/parameters.md. Both scenes are read and checked at validate time.
// The path tracers share one reference (default path tracer, ref_spp, box filter,
// independent streams), a shared artifact rendered once per run store by render_image
// (common.h: need_reference), and both use the box filter, so that they converge to the
// same image; ray cast and Whitted are deterministic (their error is 0 by construction — the
// figure shows their time).
// Outputs: image "image" with its variance (0 for deterministic methods); metrics rmse,
// rmse_debiased, rays_*; timing render_s (the reference's is in its artifact's timings.json).
#include <cmath>
#include <string_view>

#include "render/choices.h"
#include "render/drivers/common.h"
#include "render/drivers/render_solvers.h"
#include "render/limits.h"

namespace lumiflow::render {
namespace {

enum class Method { RayCast, Whitted, PathNRenderer, PathDefault };

struct MethodChoice {
  std::string_view name;
  std::string_view description;
  Method value;
  IntegratorKind integrator;
  PathVariant path_variant;  // path tracers only
};

const MethodChoice kMethods[] = {
    {"ray_cast", "ray cast on point_scene", Method::RayCast, IntegratorKind::RayCast, PathVariant::Default},
    {"whitted", "Whitted on point_scene", Method::Whitted, IntegratorKind::Whitted, PathVariant::Default},
    {"path_nrenderer", "the seed's path tracer (NRenderer's SimplePathTracing) on path_scene", Method::PathNRenderer, IntegratorKind::Path, PathVariant::NRenderer},
    {"path_default", "the default path tracer on path_scene", Method::PathDefault, IntegratorKind::Path,
     PathVariant::Default},
};

constexpr ParamDoc kIntegratorCompareDocs[] = {
    {"method", "", "ray_cast, whitted (on point_scene), path_nrenderer (the seed's path tracer), path_default "
                   "(on path_scene)"},
    {"point_scene", "", "the point-light scene (ray_cast_cornel)"},
    {"path_scene", "", "the area-light scene (path_tracing_cornel)"},
    {"spp", "", "samples per pixel"},
    {"max_depth", "", "path tracers' depth cap (Whitted uses 50)"},
    {"ref_spp", "", "samples per pixel of the path tracers' shared reference"},
};

struct CompareParams {
  Method method = Method::PathDefault;
  std::filesystem::path point_scene, path_scene;
  Json point_scene_overrides, path_scene_overrides;  // values of the scenes replaced from the spec (common.h)
  int width = 0, height = 0, spp = 1, max_depth = 4, ref_spp = 256;

  std::shared_ptr<Scene> point_loaded, path_loaded;  // the scenes as read() found them
  std::optional<harness::UsedScene> point_used, path_used;  // .json scenes as read, for the case's scene.json

  const MethodChoice& choice() const { return choice_of(kMethods, method); }
  bool path() const { return choice().integrator == IntegratorKind::Path; }

  void read(ParamReader& r) {
    r.document(kIntegratorCompareDocs);
    r.get_enum("method", method, choice_names(kMethods));
    r.require_path("point_scene", point_scene).require_path("path_scene", path_scene);
    point_scene_overrides = read_scene_overrides(r, "point_scene");
    path_scene_overrides = read_scene_overrides(r, "path_scene");
    read_image_size(r, width, height);
    r.get_in("spp", spp, 1, kMaxSamplesPerPixel).get_in("max_depth", max_depth, 0, kMaxDepth);
    r.get_in("ref_spp", ref_spp, 2, kMaxSamplesPerPixel);
    r.finish();
    point_loaded = read_scene(r, "point_scene", point_scene, point_scene_overrides, true, &point_used);
    path_loaded = read_scene(r, "path_scene", path_scene, path_scene_overrides, true, &path_used);
    RenderSettings s;
    s.width = width;
    s.height = height;
    // Path: the reference's and the image's mean and variance; else one render, written.
    estimate_images(r, s, path() ? *path_loaded : *point_loaded, path() ? 4.0 : 2.0 + kImagesWrittenAtOnce);
    if (choice().integrator == IntegratorKind::Whitted) {
      s.integrator = IntegratorKind::Whitted;
      check_whitted_tree(r, s.whitted, *point_loaded);
      estimate_whitted_stack(r, s);
    }
  }

  // The path tracers' reference: the default path tracer on path_scene, box filter, ref_spp.
  void artifacts(harness::ArtifactNeeds& needs) const {
    if (!path()) return;
    need_reference(needs, {{"scene", needs.case_params().at("path_scene")},
                           {"integrator", "path"},
                           {"filter", "box"},
                           {"width", width},
                           {"height", height},
                           {"max_depth", max_depth},
                           {"spp", ref_spp}},
                   "path_scene_overrides");
  }
};

void run_compare(const CompareParams& p, harness::CaseContext& ctx) {
  RenderSettings s;
  s.width = p.width;
  s.height = p.height;
  const bool path = p.path();
  if (const auto& used = path ? p.path_used : p.point_used) ctx.out.scene("scene", *used);
  const Scene scene = take_prepared(path ? p.path_loaded : p.point_loaded, s, ctx.out);
  if (!path) {
    s.integrator = p.choice().integrator;
    RenderOutput r = timed_render(scene, s, ctx.rng_seed, ctx.out, "render_s");
    ctx.out.metric("rmse", 0.0);
    ctx.out.metric("rmse_debiased", 0.0);
    ray_metrics(ctx.out, r.rays);
    write_render(ctx.out, "image", std::move(r), true);
    return;
  }
  s.integrator = IntegratorKind::Path;
  s.path.max_depth = p.max_depth;
  s.filter = PixelFilter::Box;
  const RenderOutput ref = stored_reference(ctx);
  set_path_variant(s.path, p.choice().path_variant);
  s.spp = p.spp;
  RenderOutput r = timed_render(scene, s, ctx.rng_seed, ctx.out, "render_s");
  double var_ref = 0;
  for (float v : ref.variance_of_mean.values()) var_ref += v;
  const double e = rmse(r.mean, ref.mean);
  ctx.out.metric("rmse", e);
  ctx.out.metric("rmse_debiased", std::sqrt(std::max(0.0, e * e - var_ref / double(ref.mean.size()))));
  ray_metrics(ctx.out, r.rays);
  // With one sample the variance is unknown (written as 0): the statistical golden then
  // asks for agreement to 1e-6, which the deterministic streams give.
  write_render(ctx.out, "image", std::move(r), true);
}

}  // namespace

harness::SolverInfo integrator_compare_solver() {
  return harness::make_solver<CompareParams>("integrator_compare", "render", 5,
                                             "ray cast, Whitted and path tracing: error against a converged reference vs time",
                                             run_compare);
}

}  // namespace lumiflow::render
