// Solver "render_vs_reference": one path-tracing setting (an estimator, a roulette setting and
// a sample count) against one converged reference of the scene, for cost–accuracy studies:
// the error it reaches and (in timings) the time it takes.
//
// Parameters: kRenderVsReferenceDocs below and every key of RenderSettings (integrators/render.h)
// except the ones the estimator sets (path_variant, sampler, nee, mis) and the roulette keys
// (set from rr); `lumiflow list --solvers --params` gives types, defaults and bounds.
// The reference is a shared artifact (common.h: need_reference): render_image with the default
// path tracer (cosine sampling, next-event estimation, MIS), no roulette, reference_spp samples
// and the case's scene, size and depth, so every setting of a study, and every study that
// names the same one, compares against one render. It depends on neither the estimator, the
// roulette nor spp.
//
// Outputs: image "image" (+ variance); metrics error (= rmse, the study's error measure), rmse,
// rel_mse = mean((x − r)² / (r² + 0.01)) over pixels and channels (the relative MSE of the
// rendering literature), mse_debiased (the reference's own noise removed), bias =
// mean(image) − mean(reference), rays_* (deterministic); timing render_s (efficiency
// 1/(MSE × time) is computed in the report from it, since timings are not results).
#include <algorithm>
#include <cmath>

#include "render/drivers/common.h"
#include "render/drivers/render_solvers.h"
#include "render/limits.h"

namespace lumiflow::render {
namespace {

// The estimators a study compares: the seed's path tracer and the default one built up.
struct EstimatorChoice {
  std::string_view name;
  std::string_view description;
  int value;
  PathVariant variant;
  HemisphereSampler sampler;
  bool nee, mis;
};
const EstimatorChoice kEstimators[] = {
    {"nrenderer", "the seed's: NRenderer's SimplePathTracing (uniform hemisphere, no light sampling, its jitter)", 0,
     PathVariant::NRenderer, HemisphereSampler::Uniform, false, false},
    {"uniform", "uniform hemisphere sampling, no light sampling", 1, PathVariant::Default, HemisphereSampler::Uniform,
     false, false},
    {"cosine", "cosine-weighted hemisphere sampling, no light sampling", 2, PathVariant::Default,
     HemisphereSampler::Cosine, false, false},
    {"cosine_nee", "cosine sampling with next-event estimation of the area lights", 3, PathVariant::Default,
     HemisphereSampler::Cosine, true, false},
    {"cosine_nee_mis", "cosine sampling, next-event estimation, light and BSDF samples by MIS (the default)", 4,
     PathVariant::Default, HemisphereSampler::Cosine, true, true},
};

constexpr ParamDoc kRenderVsReferenceDocs[] = {
    {"scene", "", "the scene: .json or NRenderer .scn, relative to the spec"},
    {"estimator", "", "nrenderer (the seed's), uniform, cosine, cosine_nee, cosine_nee_mis (the default)"},
    {"rr", "", "Russian roulette as \"<kind>[:<number>]\": none, uncompensated:<stop_p> (the seed's), fixed:<q>, "
               "throughput:<min_depth>"},
    {"reference_spp", "", "samples per pixel of the converged reference (the default path tracer)"},
};

struct RenderVsReferenceParams {
  std::filesystem::path scene;
  Json scene_overrides;  // values of the scene replaced from the spec (common.h)
  int estimator = 4;
  std::string rr = "none";
  int reference_spp = 4096;
  RenderSettings settings;
  std::shared_ptr<Scene> loaded;  // the scene as read() found it
  std::optional<harness::UsedScene> used_scene;  // a .json scene as read, for the case's scene.json

  void read(ParamReader& r) {
    r.document(kRenderVsReferenceDocs);
    r.require_path("scene", scene);
    scene_overrides = read_scene_overrides(r, "scene");
    r.get_enum("estimator", estimator, choice_names(kEstimators)).get("rr", rr);
    r.get_in("reference_spp", reference_spp, 2, kMaxSamplesPerPixel);
    for (const char* key : {"path_variant", "sampler", "nee", "mis", "roulette", "roulette_stop_p", "roulette_q",
                            "roulette_min_depth"})
      r.check(key, !r.has(key), std::string("no ") + key + " (the estimator and rr set it)");
    settings.integrator = IntegratorKind::Path;
    settings.read(r);
    r.check("integrator", settings.integrator == IntegratorKind::Path, "\"path\" (a study of path tracers)");
    const EstimatorChoice& e = choice_of(kEstimators, estimator);
    set_path_variant(settings.path, e.variant);
    if (!r.has("filter"))  // the variant's own pixel filter unless the spec names one
      settings.filter = e.variant == PathVariant::NRenderer ? PixelFilter::NRenderer : PixelFilter::Box;
    settings.path.sampler = e.sampler;
    settings.path.nee = e.nee;
    settings.path.mis = e.mis;
    const std::string rr_problem = apply_roulette_setting(rr, settings.path.roulette);
    r.check("rr", rr_problem.empty(), rr_problem);
    r.finish();
    loaded = read_scene(r, "scene", scene, scene_overrides, true, &used_scene);
    estimate_images(r, settings, *loaded, 4.0);  // the reference's and the image's mean and variance
  }

  // The reference: the default path tracer on the case's scene, size and depth.
  void artifacts(harness::ArtifactNeeds& needs) const {
    const Json& c = needs.case_params();
    Json ref = {{"scene", c.at("scene")}, {"integrator", "path"}, {"spp", reference_spp}};
    for (const char* key : {"width", "height", "max_depth", "t_min", "accel", "bvh_min_primitives"})
      if (c.contains(key)) ref[key] = c.at(key);
    need_reference(needs, std::move(ref));
  }
};

void run_render_vs_reference(const RenderVsReferenceParams& p, harness::CaseContext& ctx) {
  if (p.used_scene) ctx.out.scene("scene", *p.used_scene);
  const Scene scene = take_prepared(p.loaded, p.settings, ctx.out);
  // Step 1: the shared reference.
  const RenderOutput ref = stored_reference(ctx);
  if (ref.mean.width() != p.settings.width_for(scene) || ref.mean.height() != p.settings.height_for(scene))
    throw std::runtime_error("the reference's size differs from the case's");
  // Step 2: the setting under study, timed.
  RenderOutput img = timed_render(scene, p.settings, ctx.rng_seed, ctx.out, "render_s");
  ctx.progress.steps(1, 1);
  // Step 3: its error against the reference.
  const std::size_t n = img.mean.size();
  double mse = 0, rel = 0, var_ref = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = img.mean.data()[i], r = ref.mean.data()[i];
    mse += (x - r) * (x - r);
    rel += (x - r) * (x - r) / (r * r + 0.01);
    var_ref += ref.variance_of_mean.data()[i];
  }
  mse /= static_cast<double>(n);
  ctx.out.metric("error", std::sqrt(mse));
  ctx.out.metric("rmse", std::sqrt(mse));
  ctx.out.metric("rel_mse", rel / static_cast<double>(n));
  ctx.out.metric("mse_debiased", mse - var_ref / static_cast<double>(n));
  ctx.out.metric("bias", image_mean(img.mean) - image_mean(ref.mean));
  ray_metrics(ctx.out, img.rays);
  write_render(ctx.out, "image", std::move(img), true);
}

}  // namespace

harness::SolverInfo render_vs_reference_solver() {
  return harness::make_solver<RenderVsReferenceParams>(
      "render_vs_reference", "render", 1,
      "a path-tracing setting (estimator, roulette, spp) against a shared converged reference: error and time",
      run_render_vs_reference);
}

}  // namespace lumiflow::render
