// Golden checks: approved results in golden/<experiment>/<case>.json.
//
// Metrics pass when |x − x0| ≤ abs + rel·|x0|. Deterministic images are compared per
// pixel: a channel fails beyond `threshold`, the image fails when more than
// `max_fail_fraction` of its pixels fail. Monte Carlo images are compared statistically,
// as Mitsuba 3's render tests do: a per-pixel two-sided z-test of the difference of means
// against the combined variance of both means, at a per-pixel level corrected for the
// number of pixels (Šidák: 1 − (1 − α/2)^(1/N)), plus one aggregate test of the mean
// z-score at level α/2 that detects a small bias spread over the image; a correct renderer
// fails with probability about α however large the image is. A missing golden is a failure.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "core/image.h"
#include "harness/run_store.h"

namespace lumiflow::harness {

bool metric_within(double value, double golden, double abs_tol, double rel_tol);

struct PixelComparison {
  bool pass = false;
  std::size_t failing_pixels = 0;
  std::size_t pixels = 0;
  double max_difference = 0;
  std::string detail;
};
PixelComparison compare_per_pixel(const Image& result, const Image& golden, double threshold,
                                  double max_fail_fraction);

struct StatisticalComparison {
  bool pass = false;
  double min_p_value = 1.0;
  double per_test_alpha = 0;
  std::size_t rejected = 0;
  std::size_t tests = 0;
  double aggregate_z = 0;  // Σ z_i / √N: N(0, 1) when the images agree
  double aggregate_p = 1.0;
  std::string detail;
};
StatisticalComparison compare_statistical(const Image& mean, const Image& variance_of_mean, const Image& golden_mean,
                                          const Image& golden_variance, double alpha);

struct GoldenCheck {
  std::string what;  // "metric R_normal", "image render"
  bool pass = false;
  std::string detail;
};

struct GoldenReport {
  std::string experiment, label;
  std::filesystem::path golden_file;
  bool golden_missing = false;
  std::vector<GoldenCheck> checks;
  bool pass() const;
};

std::filesystem::path golden_file(const std::filesystem::path& golden_root, const Experiment& e, const Case& c);

// Compares a completed case with its golden record.
GoldenReport check_golden(const Experiment& e, const Case& c, const std::filesystem::path& case_dir,
                          const std::filesystem::path& golden_root);

// Rewrites the golden record of a case from its results (values from the case, tolerances
// from the spec); returns a description of what changed.
std::string update_golden(const Experiment& e, const Case& c, const std::filesystem::path& case_dir,
                          const std::filesystem::path& golden_root, const GoldenReport& before);

// The labels of the cases the spec's golden section covers (all when it lists none).
bool golden_covers(const Experiment& e, const Case& c);

}  // namespace lumiflow::harness
