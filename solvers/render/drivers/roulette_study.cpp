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
#include <optional>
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
    const std::string name = rr.substr(0, colon);
    std::optional<double> number;
    if (colon != std::string::npos && colon + 1 < rr.size()) {
      std::string problem;
      number = parse_double(rr.substr(colon + 1), problem);  // all of it: "0.5abc" is not 0.5
      r.check("rr", number.has_value(), "\"<kind>[:<number>]\" (after the colon: " + problem + ")");
    }
    std::string forms;
    const RouletteChoice* choice = nullptr;
    for (const RouletteChoice& c : kRouletteChoices) {
      forms += (forms.empty() ? "" : ", ") + std::string(c.name) + (c.number.empty() ? "" : ":<" + std::string(c.number) + ">");
      if (c.name == name) choice = &c;
    }
    r.check("rr", choice != nullptr, "one of " + forms);
    const std::string expected = choice->set(rp, number);
    r.check("rr", expected.empty(), expected);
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
  const RenderOutput ref = timed_render(scene, ref_s, reference_seed(ctx.seed), ctx.out, "reference_s");
  ctx.progress.steps(1, 2);
  // Step 2: the setting under study.
  RenderOutput img = timed_render(scene, p.settings, ctx.seed, ctx.out, "render_s");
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
  write_render(ctx.out, "image", std::move(img), stochastic);
}

}  // namespace

harness::SolverInfo roulette_study_solver() {
  return harness::make_solver<RouletteStudyParams>(
      "roulette_study", "render", 4, "a Russian roulette setting: rays, error, bias and black dots against no roulette",
      run_roulette);
}

}  // namespace lumiflow::render
