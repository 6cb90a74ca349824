// Scene values from the spec for the SPH drivers (scene_overrides, core/json_overrides.h): an
// override reaches the scene (a taller column has more particles), a misspelt path or a
// value of another type is an error naming the override and the scene file, and the case
// keeps the scene as it used it (CaseOutputs::scene).
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/json_file.h"
#include "core/param_reader.h"
#include "harness/progress.h"
#include "harness/solver.h"
#include "harness/spec.h"
#include "sph/drivers/register.h"
#include "sph/drivers/scene_params.h"
#include "sph/drivers/sph_solvers.h"
#include "support/param_errors.h"

namespace lumiflow::sph {
namespace {

namespace fs = std::filesystem;
const fs::path kSquare = fs::path(LUMIFLOW_SOURCE_DIR) / "experiments/scenes/sph/dambreak2d_square.json";

Json square_params(const Json& overrides) {
  Json p = {{"scene", kSquare.string()}};
  if (!overrides.is_null()) p["scene_overrides"] = overrides;
  return p;
}

// The scene's values after its overrides (and the experiment's keys), as the drivers read them.
WcsphParams read_params(const Json& params) {
  ParamReader r(params, "/params");
  const WcsphParams p = read_scene_and_overrides(r);
  return p;
}

harness::CaseOutputs run_briefly(const Json& overrides) {
  Json params = square_params(overrides);
  params["t_end"] = 0.002;
  params["frames"] = Json::array();
  harness::CaseOutputs out;
  harness::Progress progress(false);
  harness::CaseContext ctx{1, 0, "quick", kSquare.parent_path(), out, progress};
  ParamReader r(params, "/params");
  wcsph_run_solver().run(r, ctx);
  return out;
}

// The square column (a = dam_height = 0.4 m) made twice as tall from the spec holds twice
// the particles; the stored scene is the file with that one value replaced.
TEST(SphSceneOverrides, ATallerColumnHoldsMoreParticles) {
  const double square = count_particles(read_params(square_params(nullptr))).fluid;
  const double tall = count_particles(read_params(square_params(Json::parse(R"({"dam_height": 0.8})")))).fluid;
  EXPECT_EQ(square, 20.0 * 20.0);  // 0.4 m / 0.02 m per axis
  EXPECT_EQ(tall, 2 * square);
  // An array item by index: gravity's vertical component.
  EXPECT_EQ(read_params(square_params(Json::parse(R"({"gravity": {"1": -4.9}})"))).gravity[1], -4.9);

  const harness::CaseOutputs out = run_briefly(Json::parse(R"({"dam_height": 0.8})"));
  EXPECT_EQ(out.metrics().at("particles"), tall);
  Json expected = load_json_file(kSquare);
  expected["dam_height"] = 0.8;
  const harness::UsedScene& used = out.scenes().at("scene");
  EXPECT_EQ(used.document, expected);
  EXPECT_EQ(used.file, kSquare);
  EXPECT_EQ(used.overridden, Json::parse(R"({"/dam_height": 0.8})"));
}

TEST(SphSceneOverrides, AMisspeltPathOrAnotherTypeIsAnError) {
  const ParamError typo = testing::param_error_of(wcsph_run_solver(), square_params(Json::parse(R"({"dam_heigth": 0.8})")));
  EXPECT_EQ(typo.pointer(), "/params/scene_overrides/dam_heigth") << typo.what();
  EXPECT_NE(std::string(typo.what()).find("the scene " + kSquare.string() + " has no value at /dam_heigth"),
            std::string::npos)
      << typo.what();
  testing::expect_param_error(wcsph_run_solver(), square_params(Json::parse(R"({"walls": 3})")),
                              "/params/scene_overrides/walls", "expected a value like \"particles\"");
  testing::expect_param_error(wcsph_run_solver(), square_params(Json::parse(R"({"gravity": {"2": 1}})")),
                              "/params/scene_overrides/gravity/2", "has no value at /gravity/2");
  testing::expect_param_error(wcsph_stability_solver(), {{"dim", 2}, {"scene_overrides", {{"dam_a", 0.3}}}},
                              "/params/scene_overrides", "a scene file (key scene) to override");
  // An overridden value the scene's checks refuse names the scene file.
  const ParamError high = testing::param_error_of(wcsph_run_solver(), square_params(Json::parse(R"({"dam_height": 2.0})")));
  EXPECT_NE(std::string(high.what()).find("no higher than the tank"), std::string::npos) << high.what();
  EXPECT_EQ(high.file(), kSquare) << high.what();
}

// Each swept value is a case of its own: the override is a case parameter, in the case id.
TEST(SphSceneOverrides, EachOverrideIsACaseOfItsOwn) {
  const fs::path dir = fs::temp_directory_path() / ("lumiflow_sph_overrides_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path spec = dir / "columns.json";
  std::ofstream(spec) << R"({"name": "columns", "title": "t", "reproduces": "new", "solver": "wcsph_run",
    "params": {"scene": ")" + kSquare.string() + R"(", "t_end": 0.01},
    "sweep": {"scene_overrides.dam_height": [0.4, 0.8]},
    "outputs": {"metrics": ["particles"]}})";
  harness::SolverRegistry registry;
  register_solvers(registry);
  const auto cases = harness::expand_cases(harness::load_experiment(spec), "quick", registry);
  fs::remove_all(dir);
  ASSERT_EQ(cases.size(), 2u);
  EXPECT_NE(cases[0].id, cases[1].id);
  EXPECT_EQ(cases[1].params.at("scene_overrides"), Json::parse(R"({"dam_height": 0.8})"));
}

}  // namespace
}  // namespace lumiflow::sph
