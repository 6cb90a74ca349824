// Solver "fresnel_curve": the Fresnel reflectance of a dielectric against the incidence
// angle, from outside and from inside the medium, beside Schlick's approximation.
//
// Parameters: kFresnelCurveDocs below (types, defaults, bounds: docs/parameters.md).
//
// Outputs: series `fresnel` (theta_deg, R_outside, R_inside, schlick_outside,
// schlick_inside); metrics R_normal, brewster_deg (measured: where r_p² vanishes),
// critical_deg (measured: onset of total internal reflection from inside), and the
// largest Schlick error on each side.
#include <cmath>
#include <numbers>
#include <vector>

#include "render/drivers/render_solvers.h"
#include "render/limits.h"
#include "render/optics/fresnel.h"

namespace lumiflow::render {
namespace {

constexpr ParamDoc kFresnelCurveDocs[] = {
    {"ior", "", "index of refraction of the medium"},
    {"outside_ior", "", "index of refraction of the surrounding medium"},
    {"samples", "", "incidence angles from 0 to 90 degrees inclusive"},
};

struct FresnelCurveParams {
  double ior = 1.5;
  double outside_ior = 1.0;
  int samples = 91;

  void read(ParamReader& r) {
    r.document(kFresnelCurveDocs);
    r.get("ior", ior).get("outside_ior", outside_ior).get_in("samples", samples, 2, kMaxFresnelSamples);
    r.check("ior", ior > 0, "a positive index of refraction");
    r.check("outside_ior", outside_ior > 0, "a positive index of refraction");
    r.finish();
    r.estimate_memory("samples", samples * kSeriesBytesPerRow, "the series' rows and its CSV text");
  }
  // One row of five doubles in the series (the allocation's overhead, the rows' vector
  // grown by doubling: 1.5 on average) and its CSV text (about 17 characters a value, the
  // same growth). Measured: 424 MB peak RSS for 2,000,000 samples, 212 bytes a row.
  static constexpr double kSeriesBytesPerRow =
      5 * sizeof(double) + 16 + 1.5 * sizeof(std::vector<double>) + 1.5 * 5 * 17;
};

constexpr double kDeg = std::numbers::pi / 180.0;

// Golden-section search for the minimum of r_p² over θ in [lo, hi] (degrees): measures
// the Brewster angle from the reflectance itself rather than from its closed form.
double measured_brewster_deg(double n_in, double n_out) {
  double lo = 0.0, hi = 90.0;
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  auto rp2 = [&](double deg) { return fresnel_dielectric_terms(std::cos(deg * kDeg), n_in, n_out).rp2; };
  for (int i = 0; i < 200; ++i) {
    const double a = hi - g * (hi - lo), b = lo + g * (hi - lo);
    if (rp2(a) < rp2(b)) hi = b; else lo = a;
  }
  return 0.5 * (lo + hi);
}

// Bisection for the smallest angle with total internal reflection (from inside).
double measured_critical_deg(double n_in, double n_out) {
  if (n_in <= n_out) return 90.0;
  double lo = 0.0, hi = 90.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (fresnel_dielectric_terms(std::cos(mid * kDeg), n_in, n_out).total_internal_reflection) hi = mid;
    else lo = mid;
  }
  return hi;
}

void run_fresnel_curve(const FresnelCurveParams& p, harness::CaseContext& ctx) {
  Series s({"theta_deg", "R_outside", "R_inside", "schlick_outside", "schlick_inside"});
  double worst_out = 0, worst_in = 0;
  for (int i = 0; i < p.samples; ++i) {
    const double deg = 90.0 * i / (p.samples - 1);
    const double c = std::cos(deg * kDeg);
    const double r_out = fresnel_dielectric(c, p.outside_ior, p.ior);
    const double r_in = fresnel_dielectric(c, p.ior, p.outside_ior);
    const double s_out = fresnel_schlick(c, p.outside_ior, p.ior);
    const double s_in = fresnel_schlick(c, p.ior, p.outside_ior);
    worst_out = std::max(worst_out, std::abs(s_out - r_out));
    worst_in = std::max(worst_in, std::abs(s_in - r_in));
    s.add_row({deg, r_out, r_in, s_out, s_in});
    ctx.progress.steps(i + 1, p.samples);
  }
  ctx.out.series("fresnel", std::move(s));
  ctx.out.metric("R_normal", fresnel_dielectric(1.0, p.outside_ior, p.ior));
  ctx.out.metric("brewster_deg", measured_brewster_deg(p.outside_ior, p.ior));
  ctx.out.metric("critical_deg", measured_critical_deg(p.ior, p.outside_ior));
  ctx.out.metric("schlick_max_error_outside", worst_out);
  ctx.out.metric("schlick_max_error_inside", worst_in);
}

}  // namespace

harness::SolverInfo fresnel_curve_solver() {
  return harness::make_solver<FresnelCurveParams>(
      "fresnel_curve", "render", 1, "Fresnel reflectance of a dielectric vs incidence angle, with Schlick",
      run_fresnel_curve);
}

}  // namespace lumiflow::render
