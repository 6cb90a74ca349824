// Solver "roulette_study": one Russian-roulette setting against a reference rendered
// without roulette (seed report §2: stopP = 1e-4, "2.22 s → 1.58 s", "small black dots").
//
// Parameters: kRouletteStudyDocs below and every RenderSettings key (integrators/render.h;
// the roulette keys are set from rr, fixed uses roulette_min_depth); types, defaults and
// bounds: docs/parameters.md.
// The reference is a shared artifact (common.h: need_reference): render_image with the
// case's parameters, no roulette and ref_spp samples, so every roulette setting of a sweep
// (and any experiment asking for the same reference) compares against one render.
// Outputs: image "image" (+ variance); metrics rmse (against the reference), rmse_debiased
// (the reference's own noise removed), bias = mean(image) − mean(reference) with
// bias_standard_error, black_fraction (pixels black here but not in the reference),
// rays_* (deterministic), rays_saved_fraction (1 − rays per sample / reference's),
// efficiency_rays = 1 / (MSE × rays_total); timing render_s (the reference's is in its
// artifact's timings.json).
#include <cmath>
#include <optional>
#include <stdexcept>

#include "render/drivers/common.h"
#include "render/drivers/render_solvers.h"
#include "render/limits.h"
#include "render/scene/number_text.h"

namespace lumiflow::render {
namespace {

constexpr ParamDoc kRouletteStudyDocs[] = {
    {"scene", "", "the scene: .json or NRenderer .scn, relative to the spec"},
    {"rr", "", "the roulette setting as \"<kind>[:<number>]\": none, uncompensated:<stop_p> (the seed's), "
               "fixed:<q>, throughput:<min_depth>"},
    {"ref_spp", "", "samples per pixel of the reference without roulette; 0: 16 × spp (deterministic integrators: spp)"},
};

struct RouletteStudyParams {
  std::filesystem::path scene;
  Json scene_overrides;  // values of the scene replaced from the spec (common.h)
  std::string rr = "none";
  int ref_spp = 0;
  RenderSettings settings;
  std::shared_ptr<Scene> loaded;  // the scene as read() found it
  std::optional<harness::UsedScene> used_scene;  // a .json scene as read, for the case's scene.json

  void read(ParamReader& r) {
    r.document(kRouletteStudyDocs);
    r.require_path("scene", scene).get("rr", rr).get_in("ref_spp", ref_spp, 0, kMaxSamplesPerPixel);  // 0: 16 × spp
    scene_overrides = read_scene_overrides(r, "scene");
    settings.read(r);
    RouletteParams& rp = settings.path.roulette;
    const std::string rr_problem = apply_roulette_setting(rr, rp);
    r.check("rr", rr_problem.empty(), rr_problem);
    settings.whitted.roulette = rp;
    r.finish();
    loaded = read_scene(r, "scene", scene, scene_overrides, true, &used_scene);
    if (settings.integrator == IntegratorKind::Whitted) check_whitted_tree(r, settings.whitted, *loaded);
    estimate_images(r, settings, *loaded, 4.0);  // the reference's and the image's mean and variance
    estimate_whitted_stack(r, settings);
  }

  bool stochastic() const { return settings.integrator == IntegratorKind::Path || settings.spp > 1; }
  int reference_spp() const { return stochastic() ? (ref_spp > 0 ? ref_spp : 16 * settings.spp) : settings.spp; }

  // The reference: these parameters without roulette, with reference_spp() samples.
  void artifacts(harness::ArtifactNeeds& needs) const {
    Json ref = needs.case_params();
    for (const char* key : {"rr", "ref_spp", "roulette", "roulette_stop_p", "roulette_q", "roulette_min_depth"})
      ref.erase(key);
    ref["spp"] = reference_spp();
    need_reference(needs, std::move(ref));
  }
};

void run_roulette(const RouletteStudyParams& p, harness::CaseContext& ctx) {
  if (p.used_scene) ctx.out.scene("scene", *p.used_scene);
  const Scene scene = take_prepared(p.loaded, p.settings, ctx.out);
  const bool stochastic = p.stochastic();
  // Step 1: the reference — no roulette, more samples, independent streams (an artifact).
  const RenderOutput ref = stored_reference(ctx);
  ctx.progress.steps(1, 2);
  // Step 2: the setting under study.
  RenderOutput img = timed_render(scene, p.settings, ctx.rng_seed, ctx.out, "render_s");
  ctx.progress.steps(2, 2);
  // Step 3: error, bias (with its standard error), black dots, rays.
  const double n = static_cast<double>(img.mean.size());
  double var_img = 0, var_ref = 0;
  for (std::size_t i = 0; i < img.mean.size(); ++i) {
    var_img += img.variance_of_mean.data()[i];
    var_ref += ref.variance_of_mean.data()[i];
  }
  const double e = rmse(img.mean, ref.mean);
  ctx.out.metric("rmse", e);
  ctx.out.metric("rmse_debiased", std::sqrt(std::max(0.0, e * e - var_ref / n)));
  ctx.out.metric("bias", image_mean(img.mean) - image_mean(ref.mean));
  ctx.out.metric("bias_standard_error", std::sqrt(var_img + var_ref) / n);
  ctx.out.metric("black_fraction", new_black_fraction(img.mean, ref.mean));
  ray_metrics(ctx.out, img.rays);
  const double per_sample = double(img.rays.total()) / p.settings.spp;
  const double ref_per_sample = double(ref.rays.total()) / p.reference_spp();
  ctx.out.metric("rays_saved_fraction", 1.0 - per_sample / ref_per_sample);
  ctx.out.metric("efficiency_rays", e > 0 ? 1.0 / (e * e * double(img.rays.total())) : 0.0);
  write_render(ctx.out, "image", std::move(img), stochastic);
}

}  // namespace

harness::SolverInfo roulette_study_solver() {
  return harness::make_solver<RouletteStudyParams>(
      "roulette_study", "render", 4, "a Russian roulette setting: rays, error, bias and black dots against no roulette",
      run_roulette);
}

}  // namespace lumiflow::render
