#include "harness/golden.h"

#include <gtest/gtest.h>

#include <sstream>

#include "harness/atomic_file.h"
#include "core/rng.h"
#include "harness/runner.h"
#include "test_solvers.h"

namespace lumiflow::harness {
namespace {

namespace fs = std::filesystem;

TEST(GoldenMetric, AbsoluteAndRelativeTolerances) {
  EXPECT_TRUE(metric_within(1.0, 1.0, 0, 0));
  EXPECT_TRUE(metric_within(1.05, 1.0, 0.1, 0));
  EXPECT_FALSE(metric_within(1.2, 1.0, 0.1, 0));
  EXPECT_TRUE(metric_within(110, 100, 0, 0.1));
  EXPECT_FALSE(metric_within(111, 100, 0, 0.1));
  EXPECT_FALSE(metric_within(std::nan(""), 1.0, 1e9, 1e9));
}

TEST(GoldenImage, PerPixelThresholdAndFailingFraction) {
  Image a(10, 10, 3, 0.5f);
  Image b = a;
  EXPECT_TRUE(compare_per_pixel(a, b, 0.0, 0.0).pass);
  b.at(3, 4, 1) += 0.1f;  // one pixel of 100 off
  EXPECT_FALSE(compare_per_pixel(a, b, 0.01, 0.0).pass);
  EXPECT_TRUE(compare_per_pixel(a, b, 0.01, 0.01).pass);
  EXPECT_TRUE(compare_per_pixel(a, b, 0.2, 0.0).pass);
  EXPECT_FALSE(compare_per_pixel(a, Image(10, 9, 3), 1.0, 1.0).pass);
  b.at(0, 0, 0) = std::nanf("");
  EXPECT_FALSE(compare_per_pixel(a, b, 1.0, 0.01).pass);
}

// Two independent Monte Carlo estimates of the same image.
std::pair<Image, Image> mc_image(std::uint64_t seed, double offset, int n = 64, int size = 32) {
  Image mean(size, size, 1), var(size, size, 1);
  for (int p = 0; p < size * size; ++p) {
    double s1 = 0, s2 = 0;
    for (int i = 0; i < n; ++i) {
      const double x = Rng(seed, {std::uint64_t(p), std::uint64_t(i)}).uniform() + 0.01 * p / (size * size) + offset;
      s1 += x;
      s2 += x * x;
    }
    const double mu = s1 / n;
    mean.values()[p] = float(mu);
    var.values()[p] = float((s2 / n - mu * mu) / (n - 1));
  }
  return {mean, var};
}

TEST(GoldenImage, StatisticalTestAcceptsAnIndependentRenderOfTheSameImage) {
  const auto [m1, v1] = mc_image(1, 0.0);
  const auto [m2, v2] = mc_image(2, 0.0);
  const auto r = compare_statistical(m1, v1, m2, v2, 0.01);
  EXPECT_TRUE(r.pass) << r.detail;
  EXPECT_LT(r.per_test_alpha, 0.005 / 1000);  // corrected for 1024 pixels
}

TEST(GoldenImage, StatisticalTestRejectsABias) {
  const auto [m1, v1] = mc_image(1, 0.0);
  const auto [m2, v2] = mc_image(2, 0.03);  // a bias of ~0.6 standard errors per pixel
  const auto r = compare_statistical(m1, v1, m2, v2, 0.01);
  EXPECT_FALSE(r.pass) << r.detail;
  EXPECT_EQ(r.rejected, 0u) << "no single pixel shows it: the aggregate test must";
  EXPECT_GT(std::abs(r.aggregate_z), 5.0) << r.detail;
  // A single badly wrong pixel is found too.
  auto [m3, v3] = mc_image(3, 0.0);
  m3.values()[100] += 0.5f;
  EXPECT_FALSE(compare_statistical(m1, v1, m3, v3, 0.01).pass);
}

struct GoldenFixture {
  fs::path dir = testing::temp_dir("golden");
  SolverRegistry registry = testing::test_registry();
  std::vector<LoadedExperiment> loaded;
  RunOptions options;
  fs::path golden_root = dir / "golden";
  GoldenFixture() {
    Json spec = testing::mc_spec();
    spec["golden"] = {{"metrics", {{"estimate", {{"abs", 1e-12}}}, {"exact", {{"rel", 1e-12}}}}},
                      {"images", {{"img", {{"mode", "statistical"}, {"alpha", 0.01}}}}}};
    loaded = load_experiments({testing::write_spec(dir, "mc", spec)}, "quick", registry);
    options.out_dir = dir / "results";
    options.quiet = true;
    std::ostringstream log;
    run_experiments(loaded, registry, options, log);
  }
  const Experiment& e() const { return loaded[0].experiment; }
  const Case& c(int i) const { return loaded[0].cases[static_cast<std::size_t>(i)]; }
  fs::path case_dir(int i) const { return case_directory(options, e(), c(i)); }
};

TEST(GoldenRecord, MissingGoldenIsAFailureAndUpdateWritesIt) {
  GoldenFixture f;
  GoldenReport before = check_golden(f.e(), f.c(0), f.case_dir(0), f.golden_root);
  EXPECT_TRUE(before.golden_missing);
  EXPECT_FALSE(before.pass());
  const std::string changes = update_golden(f.e(), f.c(0), f.case_dir(0), f.golden_root, before);
  EXPECT_NE(changes.find("new golden"), std::string::npos) << changes;
  const GoldenReport after = check_golden(f.e(), f.c(0), f.case_dir(0), f.golden_root);
  EXPECT_TRUE(after.pass());
  EXPECT_TRUE(fs::exists(f.golden_root / "mc" / "power=1.img.pfm"));
  EXPECT_TRUE(fs::exists(f.golden_root / "mc" / "power=1.img.var.pfm"));
}

TEST(GoldenRecord, APerturbedOutputFails) {
  GoldenFixture f;
  update_golden(f.e(), f.c(0), f.case_dir(0), f.golden_root, check_golden(f.e(), f.c(0), f.case_dir(0), f.golden_root));
  // Perturb one metric by far more than its tolerance.
  Json metrics = read_metrics(f.case_dir(0));
  metrics["estimate"] = metrics["estimate"].get<double>() + 1e-6;
  write_file_atomic(f.case_dir(0) / "metrics.json", metrics.dump());
  GoldenReport r = check_golden(f.e(), f.c(0), f.case_dir(0), f.golden_root);
  EXPECT_FALSE(r.pass());
  // Restore it, then perturb the image: a systematic shift fails the statistical test.
  metrics["estimate"] = metrics["estimate"].get<double>() - 1e-6;
  write_file_atomic(f.case_dir(0) / "metrics.json", metrics.dump());
  Image img = read_pfm(f.case_dir(0) / "img.pfm");
  for (float& v : img.values()) v += 0.2f;
  write_file_atomic(f.case_dir(0) / "img.pfm", encode_pfm(img));
  r = check_golden(f.e(), f.c(0), f.case_dir(0), f.golden_root);
  EXPECT_FALSE(r.pass());
  bool image_failed = false;
  for (const auto& c : r.checks) image_failed |= (c.what == "image img" && !c.pass);
  EXPECT_TRUE(image_failed);
}

// A record moved by hand to another label (a renamed sweep value) fails until update rewrites it.
TEST(GoldenRecord, ARecordOfAnotherCaseFailsAndUpdateRewritesIt) {
  GoldenFixture f;
  update_golden(f.e(), f.c(0), f.case_dir(0), f.golden_root, check_golden(f.e(), f.c(0), f.case_dir(0), f.golden_root));
  const fs::path file = f.golden_root / "mc" / "power=1.json";
  Json record = parse_json_file(file);
  record["case"] = "power=old";
  write_file_atomic(file, record.dump(2));
  const GoldenReport r = check_golden(f.e(), f.c(0), f.case_dir(0), f.golden_root);
  EXPECT_FALSE(r.pass());
  bool named = false;
  for (const auto& c : r.checks) named |= c.what == "record" && c.detail.find("power=old") != std::string::npos;
  EXPECT_TRUE(named);
  update_golden(f.e(), f.c(0), f.case_dir(0), f.golden_root, r);
  EXPECT_EQ(parse_json_file(file)["case"], "power=1");
  EXPECT_TRUE(check_golden(f.e(), f.c(0), f.case_dir(0), f.golden_root).pass());
}

}  // namespace
}  // namespace lumiflow::harness
