#include "harness/golden.h"

#include <fmt/format.h>

#include <cmath>

#include "harness/atomic_file.h"
#include "harness/build_info.h"

namespace lumiflow::harness {

namespace fs = std::filesystem;

bool metric_within(double value, double golden, double abs_tol, double rel_tol) {
  if (!std::isfinite(value) || !std::isfinite(golden)) return false;
  return std::abs(value - golden) <= abs_tol + rel_tol * std::abs(golden);
}

PixelComparison compare_per_pixel(const Image& result, const Image& golden, double threshold, double max_fail_fraction) {
  PixelComparison r;
  if (!result.same_shape(golden)) {
    r.detail = fmt::format("shape {}x{}x{} differs from the golden {}x{}x{}", result.width(), result.height(),
                           result.channels(), golden.width(), golden.height(), golden.channels());
    return r;
  }
  r.pixels = static_cast<std::size_t>(result.width()) * static_cast<std::size_t>(result.height());
  const int ch = result.channels();
  std::size_t non_finite = 0;
  for (std::size_t p = 0; p < r.pixels; ++p) {
    bool fail = false;
    for (int c = 0; c < ch; ++c) {
      const double a = result.data()[p * ch + c], b = golden.data()[p * ch + c];
      const double d = std::abs(a - b);
      if (!(d <= threshold)) fail = true;  // NaN fails too
      non_finite += !std::isfinite(a) || !std::isfinite(b);
      if (std::isfinite(d)) r.max_difference = std::max(r.max_difference, d);
    }
    r.failing_pixels += fail;
  }
  const double fraction = r.pixels ? double(r.failing_pixels) / double(r.pixels) : 0.0;
  // A non-finite value is garbage, never an allowed difference.
  r.pass = fraction <= max_fail_fraction && non_finite == 0;
  r.detail = fmt::format("{}{} of {} pixels differ by more than {:g} (allowed fraction {:g}); max difference {:.3g}",
                         non_finite ? fmt::format("{} non-finite values; ", non_finite) : "", r.failing_pixels, r.pixels, threshold, max_fail_fraction, r.max_difference);
  return r;
}

StatisticalComparison compare_statistical(const Image& mean, const Image& variance_of_mean, const Image& golden_mean,
                                          const Image& golden_variance, double alpha) {
  StatisticalComparison r;
  if (!mean.same_shape(golden_mean) || !variance_of_mean.same_shape(mean) || !golden_variance.same_shape(golden_mean)) {
    r.detail = "image shapes differ from the golden";
    return r;
  }
  r.tests = mean.size();
  // The level alpha is split in two halves: per-pixel tests (Šidák-corrected, which finds
  // a few badly wrong pixels) and one aggregate test of the mean z-score (which finds a
  // small bias spread over the whole image that no single pixel can show).
  const double half = 0.5 * alpha;
  r.per_test_alpha = -std::expm1(std::log1p(-half) / double(r.tests));
  double z_sum = 0;
  std::size_t z_count = 0;
  for (std::size_t i = 0; i < r.tests; ++i) {
    const double d = double(mean.data()[i]) - double(golden_mean.data()[i]);
    const double var = double(variance_of_mean.data()[i]) + double(golden_variance.data()[i]);
    double p;
    if (!std::isfinite(d) || !std::isfinite(var)) {
      p = 0.0;
    } else if (var <= 0.0) {
      // No noise on either side (e.g. a pixel that sees only black): must agree closely.
      p = std::abs(d) <= 1e-6 * std::max(1.0, std::abs(double(golden_mean.data()[i]))) ? 1.0 : 0.0;
    } else {
      const double z = d / std::sqrt(var);
      p = std::erfc(std::abs(z) / std::sqrt(2.0));
      z_sum += z;
      ++z_count;
    }
    r.min_p_value = std::min(r.min_p_value, p);
    if (p < r.per_test_alpha) ++r.rejected;
  }
  r.aggregate_z = z_count ? z_sum / std::sqrt(double(z_count)) : 0.0;
  r.aggregate_p = std::erfc(std::abs(r.aggregate_z) / std::sqrt(2.0));
  r.pass = r.rejected == 0 && r.aggregate_p >= half;
  r.detail = fmt::format(
      "{} of {} pixel channels reject equal means at level {:.3g} (min p = {:.3g}); aggregate z = {:.2f} (p = {:.3g}, "
      "level {:g})",
      r.rejected, r.tests, r.per_test_alpha, r.min_p_value, r.aggregate_z, r.aggregate_p, half);
  return r;
}

bool GoldenReport::pass() const {
  if (golden_missing) return false;
  for (const auto& c : checks)
    if (!c.pass) return false;
  return true;
}

fs::path golden_file(const fs::path& golden_root, const Experiment& e, const Case& c) {
  return golden_root / e.name / (c.label + ".json");
}

bool golden_covers(const Experiment& e, const Case& c) {
  if (!e.golden.contains("cases")) return true;
  for (const auto& l : e.golden["cases"])
    if (l.get<std::string>() == c.label) return true;
  return false;
}

GoldenReport check_golden(const Experiment& e, const Case& c, const fs::path& case_dir, const fs::path& golden_root) {
  GoldenReport report;
  report.experiment = e.name;
  report.label = c.label;
  report.golden_file = golden_file(golden_root, e, c);
  if (!fs::is_regular_file(report.golden_file)) {
    report.golden_missing = true;
    return report;
  }
  const Json golden = parse_json_file(report.golden_file);
  validate_against_schema(golden, "golden.schema.json", report.golden_file);
  const Json metrics = read_metrics(case_dir);

  // The record is this case's: a record moved to a new label by hand (a renamed sweep value)
  // still names its old case and old image files until `golden update` rewrites it.
  {
    const std::string recorded = golden.value("case", std::string());
    GoldenCheck check{"record", recorded == c.label,
                      recorded == c.label ? "" : "the record names case \"" + recorded + "\" (run `lumiflow golden update`)"};
    if (!check.pass) report.checks.push_back(check);
  }

  // Every metric the spec asks to check must be in the golden record and in the results.
  for (const auto& [name, tol] : member_or_empty(e.golden, "metrics").items()) {
    GoldenCheck check{"metric " + name, false, ""};
    if (!golden["metrics"].contains(name)) {
      check.detail = "no golden value (run `lumiflow golden update`)";
    } else if (!metrics.contains(name)) {
      check.detail = "the case did not produce it";
    } else {
      const Json& g = golden["metrics"][name];
      const double value = metrics[name].get<double>(), expected = g["value"].get<double>();
      const double abs_tol = g.value("abs", 0.0), rel_tol = g.value("rel", 0.0);
      check.pass = metric_within(value, expected, abs_tol, rel_tol);
      check.detail = fmt::format("{:.17g} vs golden {:.17g} (abs {:g}, rel {:g}; difference {:.3g})", value, expected,
                                 abs_tol, rel_tol, value - expected);
    }
    report.checks.push_back(check);
  }
  for (const auto& [name, spec_check] : member_or_empty(e.golden, "images").items()) {
    GoldenCheck check{"image " + name, false, ""};
    if (!golden.value("images", Json::object()).contains(name)) {
      check.detail = "no golden image (run `lumiflow golden update`)";
      report.checks.push_back(check);
      continue;
    }
    const Json& g = golden["images"][name];
    const fs::path dir = report.golden_file.parent_path();
    try {
      const Image result = read_pfm(case_dir / (name + ".pfm"));
      const Image reference = read_pfm(dir / g["file"].get<std::string>());
      if (g["mode"] == "per_pixel") {
        const auto cmp = compare_per_pixel(result, reference, g.value("threshold", 1e-6), g.value("max_fail_fraction", 0.0));
        check.pass = cmp.pass;
        check.detail = cmp.detail;
      } else {
        if (!g.contains("variance_file")) throw std::runtime_error("statistical golden without variance_file");
        const Image var = read_pfm(case_dir / (name + ".var.pfm"));
        const Image ref_var = read_pfm(dir / g["variance_file"].get<std::string>());
        const auto cmp = compare_statistical(result, var, reference, ref_var, g.value("alpha", 0.01));
        check.pass = cmp.pass;
        check.detail = cmp.detail;
      }
    } catch (const std::exception& err) {
      check.detail = err.what();
    }
    report.checks.push_back(check);
  }
  return report;
}

std::string update_golden(const Experiment& e, const Case& c, const fs::path& case_dir, const fs::path& golden_root,
                          const GoldenReport& before) {
  const fs::path file = golden_file(golden_root, e, c);
  fs::create_directories(file.parent_path());
  const Json metrics = read_metrics(case_dir);
  Json old = fs::is_regular_file(file) ? parse_json_file(file) : Json::object();
  Json record = {{"experiment", e.name},
                 {"case", c.label},
                 {"case_id", c.id},
                 {"approved_from_commit", build_info().git_commit},
                 {"metrics", Json::object()}};
  std::string changes;
  for (const auto& [name, tol] : member_or_empty(e.golden, "metrics").items()) {
    const double value = metrics.at(name).get<double>();
    Json entry = {{"value", value}};
    if (tol.contains("abs")) entry["abs"] = tol["abs"];
    if (tol.contains("rel")) entry["rel"] = tol["rel"];
    const Json* previous = old.contains("metrics") && old["metrics"].contains(name) ? &old["metrics"][name] : nullptr;
    if (!previous) changes += fmt::format("  metric {}: new, {:.17g}\n", name, value);
    else if (*previous != entry)
      changes += fmt::format("  metric {}: {:.17g} -> {:.17g}\n", name, (*previous)["value"].get<double>(), value);
    record["metrics"][name] = entry;
  }
  if (e.golden.contains("images")) record["images"] = Json::object();
  for (const auto& [name, check] : member_or_empty(e.golden, "images").items()) {
    const std::string mode = check["mode"];
    Json entry = {{"mode", mode}, {"file", c.label + "." + name + ".pfm"}};
    for (const char* key : {"threshold", "max_fail_fraction", "alpha"})
      if (check.contains(key)) entry[key] = check[key];
    write_file_atomic(file.parent_path() / entry["file"].get<std::string>(), read_file(case_dir / (name + ".pfm")));
    if (mode == "statistical") {
      entry["variance_file"] = c.label + "." + name + ".var.pfm";
      write_file_atomic(file.parent_path() / entry["variance_file"].get<std::string>(),
                        read_file(case_dir / (name + ".var.pfm")));
    }
    changes += fmt::format("  image {}: {} reference written\n", name, mode);
    record["images"][name] = entry;
  }
  write_file_atomic(file, record.dump(2) + "\n");
  return fmt::format("{}/{}: {}\n{}", e.name, c.label, before.golden_missing ? "new golden" : "golden rewritten", changes);
}

}  // namespace lumiflow::harness
