// Scene values from the spec for the smoke drivers (scene_overrides, core/json_overrides.h):
// an override reaches the simulation, a misspelt path or a value of another type is an error
// naming the override and the scene file, and the case keeps the scene as it used it
// (scene.json, the manifest's "scenes"), with a case id of its own per override.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/json_file.h"
#include "core/param_reader.h"
#include "euler/drivers/euler_solvers.h"
#include "euler/drivers/register.h"
#include "harness/progress.h"
#include "harness/run_store.h"
#include "harness/spec.h"
#include "harness/solver.h"
#include "support/param_errors.h"

namespace lumiflow::euler {
namespace {

namespace fs = std::filesystem;
const fs::path kPlate = fs::path(LUMIFLOW_SOURCE_DIR) / "experiments/scenes/euler/plate2d.json";

class TempDir {
 public:
  TempDir() : dir_(fs::temp_directory_path() / ("lumiflow_euler_overrides_" + std::to_string(::getpid()))) {
    fs::create_directories(dir_);
  }
  ~TempDir() { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  const fs::path& path() const { return dir_; }

 private:
  fs::path dir_;
};

harness::CaseOutputs run_smoke(const Json& params) {
  harness::CaseOutputs out;
  harness::Progress progress(false);
  harness::CaseContext ctx{1, 0, "quick", kPlate.parent_path(), out, progress};
  ParamReader r(params, "/params");
  smoke_solver_info().run(r, ctx);
  return out;
}

Json plate_params(const Json& overrides) {
  Json p = {{"scene", kPlate.string()}, {"steps", 20}};
  if (!overrides.is_null()) p["scene_overrides"] = overrides;
  return p;
}

// A hotter source drives a faster plume (Boussinesq buoyancy ∝ temperature); the file's own
// value gives the file's bits; the scene the case keeps is the file with the value replaced.
TEST(EulerSceneOverrides, TheSourceTemperatureReachesThePlume) {
  const harness::CaseOutputs as_filed = run_smoke(plate_params(nullptr));
  const harness::CaseOutputs same = run_smoke(plate_params(Json::parse(R"({"sources": {"0": {"temperature": 1.0}}})")));
  const harness::CaseOutputs hot = run_smoke(plate_params(Json::parse(R"({"sources": {"0": {"temperature": 4}}})")));
  EXPECT_EQ(same.metrics().at("final_kinetic_energy"), as_filed.metrics().at("final_kinetic_energy"));
  EXPECT_GT(hot.metrics().at("final_kinetic_energy"), 2 * as_filed.metrics().at("final_kinetic_energy"));

  Json expected = load_json_file(kPlate);
  expected["sources"][0]["temperature"] = 4;
  const harness::UsedScene& used = hot.scenes().at("scene");
  EXPECT_EQ(used.document, expected);
  EXPECT_EQ(used.file, kPlate);
  EXPECT_EQ(used.overridden, Json::parse(R"({"/sources/0/temperature": 4})"));
  // Without overrides the case keeps the file as it is, with nothing overridden.
  EXPECT_EQ(as_filed.scenes().at("scene").document, load_json_file(kPlate));
  EXPECT_TRUE(as_filed.scenes().at("scene").overridden.empty());
}

TEST(EulerSceneOverrides, AMisspeltPathOrAnotherTypeIsAnError) {
  const ParamError typo =
      testing::param_error_of(smoke_solver_info(), plate_params(Json::parse(R"({"sources": {"0": {"temprature": 2}}})")));
  EXPECT_EQ(typo.pointer(), "/params/scene_overrides/sources/0/temprature") << typo.what();
  EXPECT_NE(std::string(typo.what()).find("the scene " + kPlate.string() + " has no value at /sources/0/temprature"),
            std::string::npos)
      << typo.what();
  testing::expect_param_error(smoke_solver_info(), plate_params(Json::parse(R"({"sources": {"1": {"density": 2}}})")),
                              "/params/scene_overrides/sources/1", "has no value at /sources/1");
  testing::expect_param_error(smoke_solver_info(), plate_params(Json::parse(R"({"sources": {"0": {"density": "thick"}}})")),
                              "/params/scene_overrides/sources/0/density", "expected a value like 1");
  testing::expect_param_error(smoke_solver_info(), plate_params(Json::parse("[1]")), "/params/scene_overrides",
                              "expected an object");
  // An overridden value the scene's reader refuses names the scene file's pointer.
  const ParamError bad =
      testing::param_error_of(smoke_solver_info(), plate_params(Json::parse(R"({"size": [0, 100]})")));
  EXPECT_EQ(bad.pointer(), "/size") << bad.what();
  EXPECT_EQ(bad.file(), kPlate) << bad.what();
}

// Through the run store: each swept value is a case of its own, whose directory holds the
// scene it used and whose manifest names the value replaced.
TEST(EulerSceneOverrides, TheCaseKeepsTheSceneItUsed) {
  TempDir t;
  const fs::path spec = t.write("plume_temperature.json", R"({"name": "plume_temperature", "title": "t",
    "reproduces": "new", "solver": "euler_smoke",
    "params": {"scene": ")" + kPlate.string() + R"(", "steps": 2},
    "sweep": {"scene_overrides.sources.0.temperature": [1.0, 2.5]},
    "outputs": {"metrics": ["final_mass"]}})");
  harness::SolverRegistry registry;
  register_solvers(registry);
  const harness::Experiment e = harness::load_experiment(spec);
  const auto cases = harness::expand_cases(e, "quick", registry);
  ASSERT_EQ(cases.size(), 2u);
  EXPECT_NE(cases[0].id, cases[1].id);
  harness::RunOptions options;
  options.out_dir = t.path() / "store";
  options.quiet = true;
  harness::Progress progress(false);
  const harness::CaseResult result = harness::run_case(e, cases[1], registry, options, progress, 1, 2);
  ASSERT_EQ(result.status, harness::CaseStatus::Computed) << result.message;

  Json expected = load_json_file(kPlate);
  expected["sources"][0]["temperature"] = 2.5;
  EXPECT_EQ(load_json_file(result.dir / "scene.json"), expected);
  const Json manifest = load_json_file(result.dir / "manifest.json");
  const Json& scene = manifest.at("scenes").at("scene");
  EXPECT_EQ(scene.at("file"), "scene.json");
  EXPECT_EQ(scene.at("overridden"), Json::parse(R"({"/sources/0/temperature": 2.5})"));
  EXPECT_EQ(fs::path(scene.at("source").get<std::string>()).filename(), "plate2d.json");
  EXPECT_EQ(manifest.at("params").at("scene_overrides"), Json::parse(R"({"sources": {"0": {"temperature": 2.5}}})"));
  const Json done = load_json_file(result.dir / "DONE");
  EXPECT_TRUE(done.at("sha256").contains("scene.json")) << done.dump();
  EXPECT_TRUE(harness::case_is_complete(result.dir));
}

}  // namespace
}  // namespace lumiflow::euler
