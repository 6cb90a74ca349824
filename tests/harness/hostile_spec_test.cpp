// Specs written to break the harness: each is refused with the file, the JSON path and what
// was expected, before anything runs or is allocated.
#include <gtest/gtest.h>

#include "harness/runner.h"
#include "harness/spec.h"
#include "test_solvers.h"

namespace lumiflow::harness {
namespace {

using testing::mc_spec;
using testing::temp_dir;
using testing::write_spec;

std::string error_for(const Json& spec, const CaseLimits& limits = CaseLimits{}, const std::string& scale = "quick") {
  const auto dir = temp_dir("hostile");
  const auto file = write_spec(dir, "mc", spec);
  try {
    expand_cases(load_experiment(file), scale, testing::test_registry(), limits);
  } catch (const SpecError& err) {
    return err.what();
  }
  return "";
}

TEST(HostileSpec, AnIntegerThatDoesNotFitIsAnErrorNamingItsKey) {
  Json s = mc_spec();
  s["params"]["samples"] = 4294967328ull;  // 2^32 + 32: wrapped to 32 before
  const std::string m = error_for(s);
  EXPECT_NE(m.find("mc.json: /params/samples: expected an integer in [-2147483648, 2147483647], got 4294967328"),
            std::string::npos)
      << m;
}

TEST(HostileSpec, ASweepWhoseCaseCountOverflowsIsAnError) {
  Json s = mc_spec();
  s["sweep"] = Json::object();
  for (int i = 0; i < 64; ++i) s["sweep"]["k" + std::to_string(100 + i)] = {1, 2};  // 2^64 wrapped to 0 cases
  const std::string m = error_for(s);
  EXPECT_NE(m.find("the sweep has more than 100000 cases"), std::string::npos) << m;
  EXPECT_NE(m.find("/sweep/k116"), std::string::npos) << m;  // 2^17 > 100000
}

TEST(HostileSpec, AnEmptySweepAxisIsAnError) {
  Json s = mc_spec();
  s["sweep"]["power"] = Json::array();
  EXPECT_NE(error_for(s).find("/sweep/power: expected"), std::string::npos) << error_for(s);
}

TEST(HostileSpec, SweepValuesThatShareALabelAreAnErrorNamingBoth) {
  Json s = mc_spec();
  s["sweep"] = {{"warning", {"a_b", "a-b"}}};  // both used to give "warning=a-b"
  const std::string m = error_for(s);
  EXPECT_NE(m.find("\"a_b\""), std::string::npos) << m;
  EXPECT_NE(m.find("\"a-b\""), std::string::npos) << m;
  EXPECT_NE(m.find("distinct case labels"), std::string::npos) << m;
}

TEST(HostileSpec, LongLabelsAreShortenedAndStayUnique) {
  Json s = mc_spec();
  s["sweep"] = {{"warning", {std::string(1000, 'x') + "1", std::string(1000, 'x') + "2"}}};
  const auto dir = temp_dir("labels");
  const auto cases = expand_cases(load_experiment(write_spec(dir, "mc", s)), "quick", testing::test_registry());
  ASSERT_EQ(cases.size(), 2u);
  EXPECT_LE(cases[0].label.size(), 120u);
  EXPECT_NE(cases[0].label, cases[1].label);
}

TEST(HostileSpec, ACaseOverTheMemoryLimitIsRefusedNamingTheKeyThatDrivesIt) {
  Json s = mc_spec();
  s["params"]["samples"] = 100000000;  // 800 MB as the test solver estimates it
  CaseLimits limits;
  limits.max_memory_bytes = 1e8;
  const std::string m = error_for(s, limits);
  EXPECT_NE(m.find("mc.json: /params/samples: this case would need about 800.0 MB (800.0 MB the samples)"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("over the memory limit of 100.0 MB"), std::string::npos) << m;
  // The same case under a limit it fits is fine, and a swept key is named by its sweep path.
  limits.max_memory_bytes = 1e9;
  EXPECT_EQ(error_for(s, limits), "");
  s["params"].erase("samples");
  s["sweep"] = {{"image_size", {8, 20000}}};
  EXPECT_NE(error_for(s, limits).find("/sweep/image_size/1: this case would need"), std::string::npos)
      << error_for(s, limits);
}

TEST(HostileSpec, LongStringsAreRefusedBeforeTheSchemaRegexSeesThem) {
  Json s = mc_spec();
  s["name"] = std::string(30000, 'n');  // overflowed the stack in std::regex
  EXPECT_NE(error_for(s).find("/name: expected a string of at most 4096 characters"), std::string::npos);
  s = mc_spec();
  s["outputs"]["metrics"].push_back(std::string(30000, 'm'));
  EXPECT_NE(error_for(s).find("/outputs/metrics/2: expected a string of at most 4096"), std::string::npos);
}

TEST(HostileSpec, DeepNestingAndHugeNumbersNameTheFile) {
  const auto dir = temp_dir("nesting");
  std::ofstream(dir / "deep.json") << std::string(100000, '[') << std::string(100000, ']');
  std::ofstream(dir / "huge.json") << R"({"name": "huge", "x": 1e999})";
  for (const char* name : {"deep.json", "huge.json"}) {
    try {
      load_experiment(dir / name);
      FAIL() << name;
    } catch (const SpecError& e) {
      EXPECT_NE(std::string(e.what()).find((dir / name).string()), std::string::npos) << e.what();
    }
  }
}

TEST(HostileSpec, AnErrorInAReferencedFileNamesThatFile) {
  // A ParamError carrying a file (a scene file's reader) is reported against that file.
  SolverRegistry reg = testing::test_registry();
  struct SceneParams {
    std::filesystem::path scene;
    void read(ParamReader& r) {
      r.require_path("scene", scene);
      const Json j = Json::parse(read_file(scene));
      ParamReader sr(j);
      sr.set_source_file(scene);
      double stiffness = 0;
      sr.get("stiffness", stiffness);
      r.finish();
    }
  };
  reg.add(make_solver<SceneParams>("test_scene", "test", 1, "reads a scene file",
                                   +[](const SceneParams&, CaseContext&) {}));
  const auto dir = temp_dir("scenefile");
  std::ofstream(dir / "block.json") << R"({"stiffness": "soft"})";
  Json s = mc_spec();
  s["solver"] = "test_scene";
  s["params"] = {{"scene", "block.json"}};
  s.erase("sweep");
  const auto file = write_spec(dir, "mc", s);
  try {
    expand_cases(load_experiment(file), "quick", reg);
    FAIL();
  } catch (const SpecError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind((dir / "block.json").string() + ": /stiffness: expected a number", 0), 0u) << m;
    EXPECT_NE(m.find("read for " + file.string()), std::string::npos) << m;
  }
}

TEST(HostileSpec, EveryInputFileIsPartOfTheCaseId) {
  const auto dir = temp_dir("inputs");
  std::ofstream(dir / "table.csv") << "1,2\n";
  Json s = mc_spec();
  s["params"]["input"] = "table.csv";
  const auto reg = testing::test_registry();
  const auto a = expand_cases(load_experiment(write_spec(dir, "mc", s)), "quick", reg);
  ASSERT_EQ(a[0].dependencies.size(), 1u);
  std::ofstream(dir / "table.csv") << "1,3\n";
  const auto b = expand_cases(load_experiment(write_spec(dir, "mc", s)), "quick", reg);
  EXPECT_NE(a[0].id, b[0].id);
}


TEST(HostileSpec, LongArraysAreRefusedBeforeTheSchemaComparesTheirItems) {
  Json s = mc_spec();
  for (int i = 0; i < 20000; ++i) s["outputs"]["metrics"].push_back("m" + std::to_string(i));  // hung in uniqueItems
  const std::string m = error_for(s);
  EXPECT_NE(m.find("/outputs/metrics: expected an array of at most 4096 items, got one of 20002"), std::string::npos)
      << m;
}

}  // namespace
}  // namespace lumiflow::harness
