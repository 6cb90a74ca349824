// Small solvers used only by the harness tests.
//   test_mc:   Monte Carlo estimate of ∫0^1 x^k dx = 1/(k+1) with per-sample streams,
//              reduced in parallel; writes a metric, a series and a mean/variance image.
//   test_gate: blocks while `gate_file` exists (after creating `started_file`), so a test
//              can kill the process in the middle of a case.
//   test_reference: a shared-artifact producer that appends a line to `counter_file` each
//              time it runs (so a test can count its runs) and reads an optional `input`.
//   test_consumer: needs a test_reference artifact (or, gated, a test_gate one) and adds
//              `offset` to its value.
//   test_flaky: a metric that differs at every run (the clock), for the repeat check.
#pragma once
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "harness/atomic_file.h"
#include "core/parallel.h"
#include "core/rng.h"
#include "harness/solver.h"

namespace lumiflow::testing {

struct McParams {
  int samples = 1000;
  int power = 2;
  int image_size = 8;
  std::string warning;  // passed to CaseOutputs::warning when not empty
  std::filesystem::path input;  // an optional input file, read as a dependency
  void read(ParamReader& r) {
    r.get("samples", samples).get("power", power).get("image_size", image_size).get("warning", warning);
    r.get_path("input", input);
    r.check("samples", samples > 1, "at least 2 samples");
    r.check("power", power >= 0, "a non-negative power");
    // As if every sample were kept: lets the tests reach the memory limit.
    r.estimate_memory("samples", 8.0 * samples, "the samples");
    r.estimate_memory("image_size", 8.0 * image_size * image_size, "the images");
    r.finish();
  }
};

inline void run_mc(const McParams& p, harness::CaseContext& ctx) {
  auto f = [&](std::uint64_t pixel, std::int64_t i) {
    Rng rng(ctx.rng_seed, {pixel, static_cast<std::uint64_t>(i)});
    return std::pow(rng.uniform(), p.power);
  };
  const double mean = deterministic_sum<double>(p.samples, [&](std::ptrdiff_t i) { return f(0, i); }) / p.samples;
  ctx.out.metric("estimate", mean);
  ctx.out.metric("exact", 1.0 / (p.power + 1));
  Series s({"i", "x"});
  for (int i = 0; i < 4; ++i) s.add_row({double(i), f(1, i)});
  ctx.out.series("samples", std::move(s));
  Image m(p.image_size, p.image_size, 1), v(p.image_size, p.image_size, 1);
  parallel_for(p.image_size * p.image_size, [&](std::ptrdiff_t px) {
    double s1 = 0, s2 = 0;
    const int n = 64;
    for (int i = 0; i < n; ++i) {
      const double x = f(static_cast<std::uint64_t>(px) + 2, i);
      s1 += x;
      s2 += x * x;
    }
    const double mu = s1 / n;
    m.values()[static_cast<std::size_t>(px)] = float(mu);
    v.values()[static_cast<std::size_t>(px)] = float((s2 / n - mu * mu) / (n - 1));
  });
  ctx.out.image_with_variance("img", std::move(m), std::move(v));
  ctx.out.timing("total", 0.0);
  if (!p.warning.empty()) ctx.out.warning(p.warning);
}

struct GateParams {
  std::string gate_file, started_file;
  void read(ParamReader& r) {
    r.require("gate_file", gate_file).require("started_file", started_file);
    r.finish();
  }
};

inline void run_gate(const GateParams& p, harness::CaseContext& ctx) {
  ctx.out.metric("before", 1.0);
  write_file_atomic(p.started_file, "started");
  while (std::filesystem::exists(p.gate_file)) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ctx.out.metric("after", 2.0);
}

struct ReferenceParams {
  int power = 2;
  std::string counter_file;
  std::filesystem::path input;
  bool fail = false;  // throw after counting the run
  int sleep_ms = 0;   // how long a run takes
  void read(ParamReader& r) {
    r.require("counter_file", counter_file).get("power", power).get_path("input", input).get("fail", fail);
    r.get("sleep_ms", sleep_ms);
    r.check("power", power >= 0, "a non-negative power");
    r.finish();
  }
};

inline void run_reference(const ReferenceParams& p, harness::CaseContext& ctx) {
  std::ofstream(p.counter_file, std::ios::app) << "computed\n";
  if (p.fail) throw std::runtime_error("the reference failed on purpose");
  std::this_thread::sleep_for(std::chrono::milliseconds(p.sleep_ms));
  Rng rng(ctx.rng_seed, {7});
  ctx.out.metric("value", 1.0 / (p.power + 1) + 1e-3 * rng.uniform());
  ctx.out.metric("input_bytes", p.input.empty() ? 0.0 : double(std::filesystem::file_size(p.input)));
  Image img(2, 2, 1, float(p.power)), var(2, 2, 1, 0.25f);
  ctx.out.image_with_variance("img", std::move(img), std::move(var));
}

struct ConsumerParams {
  int power = 2;
  double offset = 0;
  bool gated = false, fail_reference = false;
  int reference_sleep_ms = 0;
  std::string counter_file, gate_file, started_file;
  std::string input;  // the reference's input file, as the spec writes it (the artifact reads it)
  void read(ParamReader& r) {
    r.get("power", power).get("offset", offset).get("gated", gated).get("counter_file", counter_file);
    r.get("fail_reference", fail_reference).get("reference_sleep_ms", reference_sleep_ms);
    r.get("gate_file", gate_file).get("started_file", started_file).get("input", input);
    r.finish();
  }
  void artifacts(harness::ArtifactNeeds& needs) const {
    if (gated) {
      needs.need("reference", "test_gate", {{"gate_file", gate_file}, {"started_file", started_file}}, needs.rng_seed());
      return;
    }
    Json params = {{"power", power}, {"counter_file", counter_file}};
    if (needs.case_params().contains("input")) params["input"] = needs.case_params()["input"];
    if (fail_reference) params["fail"] = true;
    if (reference_sleep_ms > 0) params["sleep_ms"] = reference_sleep_ms;
    needs.need("reference", "test_reference", std::move(params), needs.rng_seed() + 1);
  }
};

inline void run_consumer(const ConsumerParams& p, harness::CaseContext& ctx) {
  const harness::StoredArtifact& ref = ctx.artifact("reference");
  ctx.out.metric("value", ref.metric(p.gated ? "after" : "value") + p.offset);
  if (!p.gated) ctx.out.metric("ref_pixel", ref.image("img").at(1, 1));
}

struct FlakyParams {
  void read(ParamReader& r) { r.finish(); }
};

inline void run_flaky(const FlakyParams&, harness::CaseContext& ctx) {
  ctx.out.metric("now", double(std::chrono::steady_clock::now().time_since_epoch().count()));
}

inline harness::SolverRegistry test_registry(int reference_version = 1) {
  harness::SolverRegistry r;
  r.add(harness::make_solver<McParams>("test_mc", "test", 1, "Monte Carlo test solver", run_mc));
  r.add(harness::make_solver<GateParams>("test_gate", "test", 1, "blocks on a file", run_gate));
  r.add(harness::make_solver<ReferenceParams>("test_reference", "test", reference_version,
                                              "an artifact producer that counts its runs", run_reference));
  r.add(harness::make_solver<ConsumerParams>("test_consumer", "test", 1, "needs a test_reference artifact", run_consumer));
  r.add(harness::make_solver<FlakyParams>("test_flaky", "test", 1, "a different metric at every run", run_flaky));
  return r;
}

// A fresh temporary directory per test.
inline std::filesystem::path temp_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("lumiflow_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::filesystem::path write_spec(const std::filesystem::path& dir, const std::string& name, const Json& spec) {
  const auto file = dir / (name + ".json");
  std::ofstream(file) << spec.dump(2);
  return file;
}

inline Json mc_spec(const std::string& name = "mc") {
  return Json{{"name", name},
              {"title", "test"},
              {"reproduces", "new"},
              {"solver", "test_mc"},
              {"params", {{"samples", 5000}}},
              {"sweep", {{"power", {1, 2}}}},
              {"outputs", {{"metrics", {"estimate", "exact"}}, {"series", {"samples"}}, {"images", {"img"}}}}};
}

}  // namespace lumiflow::testing
