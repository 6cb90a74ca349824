// Physics oracles of the integrators: furnace, glass slab, roulette (un)biasedness,
// hemisphere samplers (chi-square), thread-count independence, NRenderer semantics.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "core/parallel.h"
#include "support/stats.h"
#include "render/integrators/render.h"
#include "render/sampling/sampling.h"
#include "render/scene/scene_io.h"

namespace lumiflow::render {
namespace {

const std::filesystem::path kScenes = std::filesystem::path(LUMIFLOW_SOURCE_DIR) / "experiments/scenes/render";

// A closed Lambertian sphere of albedo rho and emission Le, seen from its centre.
Scene furnace(double rho, double le) {
  Scene s;
  Material m;
  m.diffuse = Vec3(rho);
  m.emission = Vec3(le);
  s.add_material(m);
  s.add_sphere({{0, 0, 0}, 1.0}, 0);
  s.prepare();
  return s;
}

RunningStats estimate(const Scene& s, const Ray& r, const PathParams& p, int n, std::uint64_t seed = 1) {
  RunningStats st;
  RayCounts c;
  for (int i = 0; i < n; ++i) {
    Rng rng(seed, {static_cast<std::uint64_t>(i)});
    st.add(path_radiance(s, r, p, rng, c)[0]);
  }
  return st;
}

const Ray kCentreRay{{0, 0, 0}, {0.0, 0.6, 0.8}};

TEST(Furnace, CosineSamplingGivesTheTruncatedSeriesExactly) {
  const double rho = 0.8, le = 0.5;
  const Scene s = furnace(rho, le);
  for (int depth : {1, 2, 5, 30}) {
    PathParams p;
    p.max_depth = depth;
    const RunningStats st = estimate(s, kCentreRay, p, 16);
    // Σ_{k<D} Le ρ^k = Le (1 − ρ^D)/(1 − ρ): every path has the same value.
    EXPECT_NEAR(st.mean, le * (1 - std::pow(rho, depth)) / (1 - rho), 1e-12) << depth;
    EXPECT_NEAR(st.variance(), 0.0, 1e-20);
  }
  PathParams deep;
  deep.max_depth = 400;
  EXPECT_NEAR(estimate(s, kCentreRay, deep, 4).mean, le / (1 - rho), 1e-12);  // Le/(1 − ρ)
}

TEST(Furnace, UniformSamplingIsUnbiased) {
  const double rho = 0.5, le = 1.0;
  const Scene s = furnace(rho, le);
  PathParams p;
  p.sampler = HemisphereSampler::Uniform;
  p.max_depth = 20;
  const RunningStats st = estimate(s, kCentreRay, p, 200000);
  EXPECT_NEAR(st.mean, le * (1 - std::pow(rho, 20)) / (1 - rho), 3 * st.standard_error());
}

TEST(Roulette, CompensatedVariantsAreUnbiased) {
  const double rho = 0.8, le = 1.0;
  const Scene s = furnace(rho, le);
  const int depth = 40;
  const double expected = le * (1 - std::pow(rho, depth)) / (1 - rho);  // the no-roulette mean (exact)
  for (RouletteKind kind : {RouletteKind::Fixed, RouletteKind::Throughput}) {
    for (double q : {0.1, 0.5}) {
      PathParams p;
      p.max_depth = depth;
      p.roulette.kind = kind;
      p.roulette.q = q;
      p.roulette.min_depth = 1;
      const RunningStats st = estimate(s, kCentreRay, p, 100000);
      EXPECT_GT(st.standard_error(), 0.0);
      EXPECT_NEAR(st.mean, expected, 3 * st.standard_error()) << int(kind) << " q " << q;
    }
  }
}

TEST(Roulette, SeedVariantIsBiasedByTheClosedFormAmount) {
  // Stopping with probability p at every call without compensation keeps each term
  // Le ρ^k with probability (1 − p)^(k+1): E = Le (1 − p) Σ (ρ(1 − p))^k.
  const double rho = 0.8, le = 1.0;
  const Scene s = furnace(rho, le);
  for (double stop : {0.1, 0.01}) {
    PathParams p;
    p.max_depth = 200;
    p.roulette.kind = RouletteKind::Uncompensated;
    p.roulette.stop_p = stop;
    const RunningStats st = estimate(s, kCentreRay, p, 100000);
    const double biased = le * (1 - stop) / (1 - rho * (1 - stop));
    const double unbiased = le / (1 - rho);
    EXPECT_NEAR(st.mean, biased, 4 * st.standard_error()) << stop;
    EXPECT_GT(unbiased - st.mean, 10 * st.standard_error()) << stop;  // measurably biased
    RecordProperty("seed_bias_stop_" + std::to_string(stop), std::to_string(st.mean - unbiased));
  }
}

TEST(Roulette, UnbiasedOnTheCornellBoxImageMean) {
  Scene s = load_scene(kScenes / "path_tracing_cornel.json");
  s.prepare();
  RenderSettings base;
  base.integrator = IntegratorKind::Path;
  base.filter = PixelFilter::Box;
  base.width = base.height = 16;
  base.spp = 128;
  base.path.max_depth = 12;
  auto image_mean = [&](const RenderSettings& rs, std::uint64_t seed) {
    const RenderOutput o = render(s, rs, seed);
    double m = 0, v = 0;
    for (std::size_t i = 0; i < o.mean.size(); ++i) {
      m += o.mean.data()[i];
      v += o.variance_of_mean.data()[i];
    }
    const double n = double(o.mean.size());
    return std::pair{m / n, std::sqrt(v) / n};
  };
  // The reference (no roulette) with 4× the samples: the ceiling right above the two-sided
  // light makes the estimates heavy-tailed, and a small reference underestimates its error.
  RenderSettings ref_settings = base;
  ref_settings.spp = 4 * base.spp;
  const auto ref = image_mean(ref_settings, 100);
  for (RouletteKind kind : {RouletteKind::Fixed, RouletteKind::Throughput}) {
    RenderSettings rs = base;
    rs.path.roulette.kind = kind;
    rs.path.roulette.q = 0.3;
    rs.path.roulette.min_depth = 2;
    const auto m = image_mean(rs, 200);
    EXPECT_NEAR(m.first, ref.first, 3 * std::hypot(m.second, ref.second)) << int(kind);
  }
}

// A slab of glass (n = 1.5, z ∈ [0, 1]) in front of an emitter of radiance 1: at normal
// incidence T = Σ (1 − R)² R^(2k) = (1 − R)/(1 + R) = 0.923077 with R = 0.04.
Scene slab() {
  Scene s;
  Material glass;
  glass.kind = MaterialKind::Dielectric;
  glass.ior = 1.5;
  Material emitter;
  emitter.diffuse = Vec3(0.0);
  emitter.emission = Vec3(1.0);
  s.add_material(glass);
  s.add_material(emitter);
  const Vec3 u{200, 0, 0}, v{0, 200, 0}, c{-100, -100, 0};
  s.add_parallelogram(Parallelogram::make(c, u, v, {0, 0, -1}), 0);
  s.add_parallelogram(Parallelogram::make(c + Vec3{0, 0, 1}, u, v, {0, 0, 1}), 0);
  s.add_parallelogram(Parallelogram::make(c + Vec3{0, 0, 2}, u, v, {0, 0, -1}), 1);
  s.prepare();
  return s;
}

TEST(GlassSlab, WhittedTransmitsTheMultipleReflectionSum) {
  const Scene s = slab();
  WhittedParams p;
  p.min_weight = 0.0;
  p.max_depth = 200;
  p.t_min = 1e-6;
  Rng rng(1);
  RayCounts c;
  const Vec3 L = whitted_radiance(s, {{0, 0, -1}, {0, 0, 1}}, p, rng, c);
  EXPECT_NEAR(L[0], 0.04 * 0 + 0.96 / 1.04, 1e-12);
  EXPECT_NEAR(L[0], 0.923077, 1e-6);
  // Beer–Lambert: σ_a = 0.1 per unit through a slab of thickness 1 → every internal pass ×e^−0.1.
  Scene a = slab();
  a.materials[0].absorption = Vec3(0.1);
  const double tau = std::exp(-0.1), R = 0.04;
  const Vec3 La = whitted_radiance(a, {{0, 0, -1}, {0, 0, 1}}, p, rng, c);
  EXPECT_NEAR(La[0], (1 - R) * (1 - R) * tau / (1 - R * R * tau * tau), 1e-12);
}

TEST(GlassSlab, PathTracerTransmitsOnAverage) {
  const Scene s = slab();
  PathParams p;
  p.max_depth = 100;
  p.t_min = 1e-6;
  const RunningStats st = estimate(s, {{0, 0, -1}, {0, 0, 1}}, p, 200000);
  EXPECT_NEAR(st.mean, 0.96 / 1.04, 3 * st.standard_error());
}

TEST(GlassSlab, SeedWhittedIgnoresFresnel) {
  // The seed sums reflected and refracted colour unweighted: the slab transmits 1.
  const Scene s = slab();
  WhittedParams p;
  p.variant = WhittedVariant::Unweighted;
  p.t_min = 1e-6;
  Rng rng(1);
  RayCounts c;
  const Vec3 L = whitted_radiance(s, {{0, 0, -1}, {0, 0, 1}}, p, rng, c);
  EXPECT_GT(L[0], 0.999);
}

double chi_square(bool cosine, int n, int nz, int nphi) {
  std::vector<double> counts(static_cast<std::size_t>(nz * nphi), 0.0);
  Rng rng(42);
  for (int i = 0; i < n; ++i) {
    const double u1 = rng.uniform(), u2 = rng.uniform();
    const Vec3 w = cosine ? sample_cosine_hemisphere(u1, u2) : sample_uniform_hemisphere(u1, u2);
    EXPECT_NEAR(length(w), 1.0, 1e-12);
    // Equal-probability bins: z uniform (uniform pdf) or z² uniform (cosine pdf: P(z ≤ a) = a²).
    const double f = cosine ? w[2] * w[2] : w[2];
    const int bz = std::min(nz - 1, static_cast<int>(f * nz));
    double phi = std::atan2(w[1], w[0]);
    if (phi < 0) phi += 2 * kPi;
    const int bp = std::min(nphi - 1, static_cast<int>(phi / (2 * kPi) * nphi));
    counts[static_cast<std::size_t>(bz * nphi + bp)] += 1;
  }
  const double expected = double(n) / (nz * nphi);
  double chi2 = 0;
  for (double c : counts) chi2 += (c - expected) * (c - expected) / expected;
  return chi2;
}

TEST(Sampling, HemisphereSamplersPassChiSquare) {
  // 80 bins, 79 degrees of freedom: the 0.999 quantile is 124.8.
  EXPECT_LT(chi_square(false, 200000, 10, 8), 124.8);
  EXPECT_LT(chi_square(true, 200000, 10, 8), 124.8);
  // The wrong pdf must fail: cosine samples binned as if uniform.
  std::vector<double> c(10, 0.0);
  Rng rng(3);
  for (int i = 0; i < 100000; ++i) c[std::min<std::size_t>(9, std::size_t(sample_cosine_hemisphere(rng.uniform(), rng.uniform())[2] * 10))] += 1;
  double chi2 = 0;
  for (double x : c) chi2 += (x - 1e4) * (x - 1e4) / 1e4;
  EXPECT_GT(chi2, 1000.0);
  EXPECT_NEAR(uniform_hemisphere_pdf(), 1 / (2 * kPi), 1e-15);
}

TEST(Sampling, OnbIsOrthonormal) {
  Rng rng(8);
  for (int i = 0; i < 1000; ++i) {
    const Vec3 n = normalize(Vec3{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)});
    const Onb f(n);
    EXPECT_NEAR(dot(f.u, f.v), 0, 1e-14);
    EXPECT_NEAR(dot(f.u, f.w), 0, 1e-14);
    EXPECT_NEAR(length(f.u), 1, 1e-14);
    EXPECT_NEAR(length(f.to_world({0, 0, 1}) - n), 0, 1e-14);
  }
}

TEST(Render, SameBitsForOneAndTwoThreads) {
  Scene w = load_scene(kScenes / "whitted_cornell.json");
  w.prepare();
  Scene p = load_scene(kScenes / "pt_glass.json");
  p.prepare();
  for (int which = 0; which < 3; ++which) {
    RenderSettings s;
    s.width = s.height = 40;
    const Scene* scene = &w;
    if (which == 1) { s.whitted.variant = WhittedVariant::Unweighted; s.whitted.roulette.kind = RouletteKind::Uncompensated; s.whitted.roulette.stop_p = 0.05; }
    if (which == 2) { s.integrator = IntegratorKind::Path; s.filter = PixelFilter::Box; s.spp = 4; s.path.roulette.kind = RouletteKind::Throughput; scene = &p; }
    RenderOutput one, two;
    { ThreadScope t(1); one = render(*scene, s, 9); }
    { ThreadScope t(2); two = render(*scene, s, 9); }
    EXPECT_EQ(one.mean.values(), two.mean.values()) << which;
    EXPECT_EQ(one.variance_of_mean.values(), two.variance_of_mean.values()) << which;
    EXPECT_EQ(one.rays.total(), two.rays.total()) << which;
  }
}

TEST(RayCast, NRendererSemantics) {
  Scene s = load_scene(kScenes / "ray_cast_cornel.json");
  s.prepare();
  RenderSettings rs;
  rs.integrator = IntegratorKind::RayCast;
  rs.width = rs.height = 50;
  const RenderOutput o = render(s, rs, 0);
  // Red wall (x = +278) on the image's left, green on the right.
  EXPECT_GT(o.mean.at(2, 25, 0), o.mean.at(2, 25, 1));
  EXPECT_GT(o.mean.at(47, 25, 1), o.mean.at(47, 25, 0));
  EXPECT_EQ(o.mean.at(2, 25, 2), 0.0f);  // the comma quirk: Red has no blue
  // One primary and at most one shadow ray per pixel.
  EXPECT_EQ(o.rays.primary, 2500);
  EXPECT_LE(o.rays.shadow, 2500);
  EXPECT_EQ(o.rays.secondary, 0);
}

}  // namespace
}  // namespace lumiflow::render
