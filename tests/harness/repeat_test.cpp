// Repeated timed runs: bit-identical results or a clear failure, and timings.json with the
// median, min, max and every run of each timing and the load average around them.
#include "harness/repeat.h"

#include <gtest/gtest.h>

#include <sstream>

#include "harness/golden.h"
#include "harness/runner.h"
#include "test_solvers.h"

namespace lumiflow::harness {
namespace {

namespace fs = std::filesystem;
using testing::mc_spec;
using testing::temp_dir;
using testing::write_spec;

struct RepeatRun {
  fs::path dir;
  SolverRegistry registry = testing::test_registry();
  std::vector<LoadedExperiment> loaded;
  RunOptions options;
  RepeatRun(const std::string& name, const Json& spec) : dir(temp_dir(name)) {
    loaded = load_experiments({write_spec(dir, spec["name"], spec)}, "quick", registry);
    options.out_dir = dir / "results";
    options.quiet = true;
  }
  RunSummary run(std::string* log_text = nullptr) {
    std::ostringstream log;
    const RunSummary s = run_experiments(loaded, registry, options, log);
    if (log_text) *log_text = log.str();
    return s;
  }
  fs::path case_dir(std::size_t i = 0) const { return case_directory(options, loaded[0].experiment, loaded[0].cases[i]); }
};

void expect_statistics(const Json& t, std::size_t runs, const std::string& what) {
  ASSERT_TRUE(t.is_object()) << what;
  ASSERT_EQ(t["runs"].size(), runs) << what;
  std::vector<double> v = t["runs"].get<std::vector<double>>();
  std::sort(v.begin(), v.end());
  EXPECT_EQ(t["min"].get<double>(), v.front()) << what;
  EXPECT_EQ(t["max"].get<double>(), v.back()) << what;
  EXPECT_EQ(t["median"].get<double>(), runs % 2 ? v[runs / 2] : 0.5 * (v[runs / 2 - 1] + v[runs / 2])) << what;
}

TEST(Repeat, TimingsHoldEveryRunWithMedianMinMaxAndTheLoadAverage) {
  Json spec = mc_spec();
  spec["repeat"] = 3;
  RepeatRun r("repeat_timings", spec);
  std::string log;
  const RunSummary s = r.run(&log);
  ASSERT_EQ(s.computed, 2) << (s.failures.empty() ? "" : s.failures[0]);
  EXPECT_NE(log.find("(first of 3 identical runs)"), std::string::npos) << log;
  const Json t = Json::parse(read_file(r.case_dir() / "timings.json"));
  EXPECT_EQ(t["repeat"], 3);
  EXPECT_EQ(t["load_average"]["before"].size(), 3u);
  EXPECT_EQ(t["load_average"]["after"].size(), 3u);
  for (const char* name : {"wall_s", "cpu_s", "total"}) expect_statistics(t["timings"][name], 3, name);
  EXPECT_GT(t["timings"]["wall_s"]["min"].get<double>(), 0.0);
  EXPECT_EQ(Json::parse(read_file(r.case_dir() / "manifest.json"))["repeat"], 3);
}

TEST(Repeat, ResultsAreTheBitsOfASingleRun) {
  Json spec = mc_spec();
  RepeatRun once("repeat_once", spec);
  once.run();
  spec["repeat"] = 4;
  RepeatRun four("repeat_four", spec);
  four.run();
  ASSERT_EQ(once.loaded[0].cases[0].id, four.loaded[0].cases[0].id) << "repeat is not part of the case id";
  for (const char* file : {"metrics.json", "samples.csv", "img.pfm", "img.var.pfm"})
    EXPECT_EQ(read_file(once.case_dir() / file), read_file(four.case_dir() / file)) << file;
  const Json t = Json::parse(read_file(once.case_dir() / "timings.json"));
  EXPECT_EQ(t["repeat"], 1);
  expect_statistics(t["timings"]["wall_s"], 1, "wall_s");
}

TEST(Repeat, ANonDeterministicSolverFailsWithWhatDiffered) {
  const Json spec = {{"name", "flaky"},  {"title", "t"}, {"reproduces", "new"}, {"solver", "test_flaky"},
                     {"params", Json::object()}, {"repeat", 2}, {"outputs", {{"metrics", {"now"}}}}};
  RepeatRun r("repeat_flaky", spec);
  const RunSummary s = r.run();
  EXPECT_EQ(s.failed, 1);
  ASSERT_EQ(s.failures.size(), 1u);
  EXPECT_NE(s.failures[0].find("repetition 2 of 2 did not give the same bits as the first (metric 'now': "),
            std::string::npos)
      << s.failures[0];
  EXPECT_NE(s.failures[0].find("must be deterministic"), std::string::npos) << s.failures[0];
  EXPECT_FALSE(case_is_complete(r.case_dir()));
  for (const auto& e : fs::directory_iterator(r.case_dir().parent_path()))
    EXPECT_EQ(e.path().filename().string().find(".staging"), std::string::npos) << e.path();
  // One run cannot see it.
  Json single = spec;
  single.erase("repeat");
  RepeatRun one("repeat_flaky_once", single);
  EXPECT_EQ(one.run().computed, 1);
}

TEST(Repeat, AScaleRepeatReplacesTheExperimentsAndIsValidated) {
  Json spec = mc_spec();
  spec["repeat"] = 4;
  spec["scales"] = {{"quick", {{"repeat", 2}}}};
  const RepeatRun r("repeat_scale", spec);
  EXPECT_EQ(r.loaded[0].experiment.repeat_for("quick"), 2);
  EXPECT_EQ(r.loaded[0].experiment.repeat_for("full"), 4);
  for (const Json& bad : {Json(0), Json(1001), Json(2.5), Json("3")}) {
    spec["repeat"] = bad;
    const fs::path file = write_spec(temp_dir("repeat_bad"), "mc", spec);
    try {
      load_experiment(file);
      FAIL() << "repeat " << bad.dump() << " was accepted";
    } catch (const SpecError& e) {
      EXPECT_EQ(e.pointer(), "/repeat") << e.what();
    }
  }
}

TEST(Repeat, ACaseTimedFewerTimesThanAskedIsRecomputed) {
  Json spec = mc_spec();
  RepeatRun r("repeat_more", spec);
  r.run();
  spec["repeat"] = 3;
  r.loaded = load_experiments({write_spec(r.dir, "mc", spec)}, "quick", r.registry);
  std::string log;
  EXPECT_EQ(r.run(&log).computed, 2);
  EXPECT_NE(log.find("(recomputed: timed 1 time(s), the spec asks for 3)"), std::string::npos) << log;
  EXPECT_EQ(r.run().skipped, 2);
  spec["repeat"] = 2;  // fewer than stored: the stored timings stand
  r.loaded = load_experiments({write_spec(r.dir, "mc", spec)}, "quick", r.registry);
  EXPECT_EQ(r.run().skipped, 2);
}

TEST(Repeat, TimingsNeverEnterGoldens) {
  Json spec = mc_spec();
  spec["repeat"] = 2;
  spec["golden"] = {{"metrics", {{"estimate", {{"abs", 1e-12}}}}}, {"images", {{"img", {{"mode", "statistical"}}}}}};
  RepeatRun r("repeat_golden", spec);
  r.run();
  const fs::path golden = r.dir / "golden";
  update_golden(r.loaded[0].experiment, r.loaded[0].cases[0], r.case_dir(), golden, GoldenReport{});
  const Json record = Json::parse(read_file(golden_file(golden, r.loaded[0].experiment, r.loaded[0].cases[0])));
  EXPECT_EQ(record["metrics"].size(), 1u);
  const std::string text = record.dump();
  for (const char* word : {"wall_s", "cpu_s", "total", "timings", "median"})
    EXPECT_EQ(text.find(word), std::string::npos) << word << " in " << text;
}

TEST(Repeat, StatisticsAndTheOlderFlatForm) {
  const Json odd = timing_statistics({3.0, 1.0, 2.0});
  EXPECT_EQ(odd["median"], 2.0);
  EXPECT_EQ(odd["min"], 1.0);
  EXPECT_EQ(odd["max"], 3.0);
  EXPECT_EQ(odd["runs"], Json::array({3.0, 1.0, 2.0})) << "runs keep their order";
  EXPECT_EQ(timing_statistics({4.0, 1.0, 2.0, 3.0})["median"], 2.5);
  EXPECT_EQ(stored_repeat(Json{{"render_s", 1.5}}), 1);
  EXPECT_EQ(stored_repeat(Json{{"repeat", 5}, {"timings", Json::object()}}), 5);
}

TEST(Repeat, TheHarnesssTimingNamesAreReserved) {
  CaseOutputs out;
  EXPECT_THROW(out.timing("wall_s", 1.0), std::invalid_argument);
  EXPECT_THROW(out.timing("cpu_s", 1.0), std::invalid_argument);
  EXPECT_NO_THROW(out.timing("render_s", 1.0));
}

TEST(Repeat, FirstDifferenceNamesWhatDiffers) {
  CaseOutputs a, b;
  a.metric("x", 1.0);
  b.metric("x", 1.0);
  EXPECT_EQ(first_difference(a, b), "");
  Image i(2, 2, 1, 0.5f), j(2, 2, 1, 0.5f);
  j.at(1, 0) = 0.25f;
  a.image_with_variance("img", i, i);
  b.image_with_variance("img", i, j);
  EXPECT_NE(first_difference(a, b).find("the variance of image 'img': value 1"), std::string::npos) << first_difference(a, b);
  b.metric("y", 2.0);
  EXPECT_NE(first_difference(a, b).find("metric 'y' is missing"), std::string::npos) << first_difference(a, b);
  CaseOutputs c, d;
  c.metric("z", 0.0);
  d.metric("z", -0.0);
  EXPECT_NE(first_difference(c, d), "") << "0 and -0 are different bits";
}

}  // namespace
}  // namespace lumiflow::harness
