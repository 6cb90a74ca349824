// Solver "roulette_study": one Russian-roulette setting against a reference rendered
// without roulette (seed report §2: stopP = 1e-4, "2.22 s → 1.58 s", "small black dots").
//
// Parameters (defaults): scene (required), rr "none" — the roulette setting as
// "<kind>[:<value>]": none, seed:<stop_p>, fixed:<q>, throughput:<min_depth>;
// ref_spp 0 (0: 16 × spp; deterministic integrators use spp); every RenderSettings key
// (integrators/render.h; roulette keys are set from rr). fixed uses roulette_min_depth
// (default 3).
// Outputs: image "image" (+ variance); metrics rmse (against the reference), rmse_debiased
// (the reference's own noise removed), bias = mean(image) − mean(reference) with
// bias_standard_error, black_fraction (pixels black here but not in the reference),
// rays_* (deterministic), rays_saved_fraction (1 − rays per sample / reference's),
// efficiency_rays = 1 / (MSE × rays_total); timings render_s, reference_s.
#include <cmath>
#include <stdexcept>

#include "render/drivers/common.h"
#include "render/drivers/render_solvers.h"
#include "render/limits.h"
#include "render/scene/number_text.h"

namespace lumiflow::render {
namespace {

struct RouletteStudyParams {
  std::filesystem::path scene;
  std::string rr = "none";
  int ref_spp = 0;
  RenderSettings settings;
  std::shared_ptr<Scene> loaded;  // the scene as read() found it

  void read(ParamReader& r) {
    r.require_path("scene", scene).get("rr", rr).get_in("ref_spp", ref_spp, 0, kMaxSamplesPerPixel);  // 0: 16 × spp
    settings.read(r);
    RouletteParams& rp = settings.path.roulette;
    const auto colon = rr.find(':');
    const std::string kind = rr.substr(0, colon);
    const std::string value = colon == std::string::npos ? "" : rr.substr(colon + 1);
    double v = 0;
    if (!value.empty()) {
      std::string problem;
      const auto parsed = parse_double(value, problem);  // all of it: "0.5abc" is not 0.5
      r.check("rr", parsed.has_value(), "\"<kind>[:<number>]\" (after the colon: " + problem + ")");
      v = *parsed;
    }
    if (kind == "none") rp.kind = RouletteKind::None;
    else if (kind == "seed") { rp.kind = RouletteKind::Seed; rp.stop_p = value.empty() ? 1e-4 : v; }
    else if (kind == "fixed") { rp.kind = RouletteKind::Fixed; rp.q = value.empty() ? 0.25 : v; }
    else if (kind == "throughput") {
      rp.kind = RouletteKind::Throughput;
      r.check("rr", value.empty() || (v == std::floor(v) && v >= 0 && v <= kMaxDepth),
              "throughput:<min_depth> with an integer depth in [0, " + std::to_string(kMaxDepth) + "]");
      if (!value.empty()) rp.min_depth = static_cast<int>(v);
    }
    else r.check("rr", false, "one of none, seed:<p>, fixed:<q>, throughput:<min_depth>");
    r.check("rr", rp.stop_p >= 0 && rp.stop_p < 1 && rp.q >= 0 && rp.q < 1 && rp.min_depth >= 0,
            "a probability in [0, 1) or a depth >= 0");
    settings.whitted.roulette = rp;
    r.finish();
    loaded = read_scene(r, "scene", scene);
    if (settings.integrator == IntegratorKind::Whitted) check_whitted_tree(r, settings.whitted, *loaded);
    estimate_images(r, settings, *loaded, 4.0);  // the reference's and the image's mean and variance
    estimate_whitted_stack(r, settings);
  }
};

void run_roulette(const RouletteStudyParams& p, harness::CaseContext& ctx) {
  const Scene scene = take_prepared(p.loaded, p.settings, ctx.out);
  const bool stochastic = p.settings.integrator == IntegratorKind::Path || p.settings.spp > 1;
  // Step 1: the reference — no roulette, more samples, independent streams.
  RenderSettings ref_s = p.settings;
  ref_s.path.roulette = ref_s.whitted.roulette = RouletteParams{};
  ref_s.spp = stochastic ? (p.ref_spp > 0 ? p.ref_spp : 16 * p.settings.spp) : p.settings.spp;
  const Stopwatch tr;
  const RenderOutput ref = render(scene, ref_s, ctx.seed + 0x9e3779b9ULL);
  ctx.out.timing("reference_s", tr.seconds());
  ctx.progress.steps(1, 2);
  // Step 2: the setting under study.
  const Stopwatch t;
  RenderOutput img = render(scene, p.settings, ctx.seed);
  ctx.out.timing("render_s", t.seconds());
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
  const double ref_per_sample = double(ref.rays.total()) / ref_s.spp;
  ctx.out.metric("rays_saved_fraction", 1.0 - per_sample / ref_per_sample);
  ctx.out.metric("efficiency_rays", e > 0 ? 1.0 / (e * e * double(img.rays.total())) : 0.0);
  if (stochastic)
    ctx.out.image_with_variance("image", std::move(img.mean), std::move(img.variance_of_mean), harness::Display::Sqrt);
  else
    ctx.out.image("image", std::move(img.mean), harness::Display::Sqrt);
}

}  // namespace

harness::SolverInfo roulette_study_solver() {
  return harness::make_solver<RouletteStudyParams>(
      "roulette_study", "render", 4, "a Russian roulette setting: rays, error, bias and black dots against no roulette",
      run_roulette);
}

}  // namespace lumiflow::render
