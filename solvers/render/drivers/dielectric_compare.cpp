// Solver "dielectric_compare": the same scene through Whitted with exact Fresnel weighting
// and total internal reflection, and through the seed's unweighted dielectric (local +
// reflected + refracted, IOR fixed at 1.5, decay only as a cut-off).
//
// Parameters: kDielectricDocs below and width, height (render.h); min_weight is subject to
// the ray-tree bound of check_whitted_tree (render.h).
// Outputs: images exact, unweighted, difference (|unweighted − exact| per channel); metrics
// mean_exact, mean_unweighted, mean_abs_difference, max_abs_difference, changed_fraction
// (pixels differing by more than 1e-3 in a channel), rays_* of each variant (prefixes
// exact_, unweighted_); timings exact_s, unweighted_s.
#include <algorithm>

#include "render/drivers/common.h"
#include "render/drivers/render_solvers.h"
#include "render/limits.h"

namespace lumiflow::render {
namespace {

constexpr ParamDoc kDielectricDocs[] = {
    {"scene", "", "the scene with a dielectric: .json or NRenderer .scn, relative to the spec"},
    {"max_depth", "", "Whitted's tree depth"},
    {"min_weight", "", "exact variant: a branch whose weight falls below this is not traced"},
};

struct DielectricParams {
  std::filesystem::path scene;
  Json scene_overrides;  // values of the scene replaced from the spec (common.h)
  int width = 0, height = 0, max_depth = 50;
  double min_weight = 1e-4;
  std::shared_ptr<Scene> loaded;  // the scene as read() found it
  std::optional<harness::UsedScene> used_scene;  // a .json scene as read, for the case's scene.json

  void read(ParamReader& r) {
    r.document(kDielectricDocs);
    r.require_path("scene", scene);
    scene_overrides = read_scene_overrides(r, "scene");
    read_image_size(r, width, height);
    r.get_in("max_depth", max_depth, 0, kMaxDepth);
    r.get("min_weight", min_weight);
    r.check("min_weight", min_weight >= 0, "a weight >= 0");
    r.finish();
    loaded = read_scene(r, "scene", scene, scene_overrides, true, &used_scene);
    const RenderSettings s = settings();
    check_whitted_tree(r, s.whitted, *loaded);
    estimate_images(r, s, *loaded, 5.0);  // both renders' mean and variance, the difference
    estimate_whitted_stack(r, s);
  }
  // The exact variant's settings (run() then switches to the seed's).
  RenderSettings settings() const {
    RenderSettings s;
    s.width = width;
    s.height = height;
    s.whitted.max_depth = max_depth;
    s.whitted.min_weight = min_weight;
    return s;
  }
};

void run_dielectric(const DielectricParams& p, harness::CaseContext& ctx) {
  RenderSettings s = p.settings();
  if (p.used_scene) ctx.out.scene("scene", *p.used_scene);
  const Scene scene = take_prepared(p.loaded, s, ctx.out);
  RenderOutput exact = timed_render(scene, s, ctx.rng_seed, ctx.out, "exact_s");
  ctx.progress.steps(1, 2);
  s.whitted.variant = WhittedVariant::Unweighted;
  RenderOutput unweighted = timed_render(scene, s, ctx.rng_seed, ctx.out, "unweighted_s");
  ctx.progress.steps(2, 2);

  Image diff(exact.mean.width(), exact.mean.height(), 3);
  double sum = 0, worst = 0;
  std::size_t changed = 0;
  for (int y = 0; y < diff.height(); ++y)
    for (int x = 0; x < diff.width(); ++x) {
      bool ch = false;
      for (int c = 0; c < 3; ++c) {
        const double d = std::abs(double(unweighted.mean.at(x, y, c)) - double(exact.mean.at(x, y, c)));
        diff.at(x, y, c) = static_cast<float>(d);
        sum += d;
        worst = std::max(worst, d);
        ch |= d > 1e-3;
      }
      changed += ch;
    }
  ctx.out.metric("mean_exact", image_mean(exact.mean));
  ctx.out.metric("mean_unweighted", image_mean(unweighted.mean));
  ctx.out.metric("mean_abs_difference", sum / static_cast<double>(diff.size()));
  ctx.out.metric("max_abs_difference", worst);
  ctx.out.metric("changed_fraction", static_cast<double>(changed) / (double(diff.width()) * diff.height()));
  ray_metrics(ctx.out, exact.rays, "exact_");
  ray_metrics(ctx.out, unweighted.rays, "unweighted_");
  ctx.out.image("exact", std::move(exact.mean), harness::Display::Sqrt);
  ctx.out.image("unweighted", std::move(unweighted.mean), harness::Display::Sqrt);
  ctx.out.image("difference", std::move(diff), harness::Display::Sqrt);
}

}  // namespace

harness::SolverInfo dielectric_compare_solver() {
  return harness::make_solver<DielectricParams>(
      "dielectric_compare", "render", 5, "Whitted dielectric: exact Fresnel + TIR against the seed's unweighted sum",
      run_dielectric);
}

}  // namespace lumiflow::render
