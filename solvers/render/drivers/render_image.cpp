// Solver "render_image": one image of a scene with one integrator (ray cast, Whitted or
// path tracing).
//
// Parameters: kRenderImageDocs below and every key of RenderSettings (integrators/render.h);
// `lumiflow list --solvers --params` gives their types, defaults and bounds.
//
// Limits: RenderSettings' (render.h, limits.h); the scene is read and checked at validate
// time (common.h: read_scene), its OBJ files are inputs of the case.
//
// Outputs: image "image" (linear radiance; PNG with NRenderer's clamp + sqrt gamma; with
// its variance when spp > 1); metrics rays_* (deterministic counts), mean_radiance,
// black_fraction; timings render_s, scene_s (reading it in read() is not counted); the scene
// readers' warnings.
#include "render/drivers/common.h"
#include "render/drivers/render_solvers.h"

namespace lumiflow::render {
namespace {

constexpr ParamDoc kRenderImageDocs[] = {
    {"scene", "", "the scene: .json (experiments/scenes/render) or NRenderer .scn, relative to the spec"},
    {"comma_quirk", "", ".scn only: read a comma as NRenderer's parser does (docs/seed.md#nrenderer-scn)"},
};

struct RenderImageParams {
  std::filesystem::path scene;
  Json scene_overrides;  // values of the scene replaced from the spec (common.h)
  bool comma_quirk = true;
  RenderSettings settings;
  std::shared_ptr<Scene> loaded;  // the scene as read() found it
  std::optional<harness::UsedScene> used_scene;  // a .json scene as read, for the case's scene.json

  void read(ParamReader& r) {
    r.document(kRenderImageDocs);
    r.require_path("scene", scene).get("comma_quirk", comma_quirk);
    scene_overrides = read_scene_overrides(r, "scene");
    settings.read(r);
    r.finish();
    loaded = read_scene(r, "scene", scene, scene_overrides, comma_quirk, &used_scene);
    if (settings.integrator == IntegratorKind::Whitted) check_whitted_tree(r, settings.whitted, *loaded);
    // The render's mean and variance; then the mean (and the variance) written.
    estimate_images(r, settings, *loaded, settings.spp > 1 ? 2.0 + kImagesWrittenAtOnce : 1.0 + kImagesWrittenAtOnce);
    estimate_whitted_stack(r, settings);
  }
};

void run_render_image(const RenderImageParams& p, harness::CaseContext& ctx) {
  const Stopwatch load;
  if (p.used_scene) ctx.out.scene("scene", *p.used_scene);
  const Scene scene = take_prepared(p.loaded, p.settings, ctx.out);
  ctx.out.timing("scene_s", load.seconds());
  RenderOutput r = timed_render(scene, p.settings, ctx.rng_seed, ctx.out, "render_s");
  ray_metrics(ctx.out, r.rays);
  ctx.out.metric("mean_radiance", image_mean(r.mean));
  ctx.out.metric("black_fraction", new_black_fraction(r.mean, Image(r.mean.width(), r.mean.height(), 3, 1.0f)));
  write_render(ctx.out, "image", std::move(r), p.settings.spp > 1);
}

}  // namespace

harness::SolverInfo render_image_solver() {
  return harness::make_solver<RenderImageParams>("render_image", "render", 4,
                                                 "one image of a scene by ray cast, Whitted or path tracing",
                                                 run_render_image);
}

}  // namespace lumiflow::render
