// Hostile parameters found by fuzzing the euler drivers: each is refused before the run with a
// ParamError naming the key (and the scene file that holds it), or the run stops with a
// BlowUpError naming the step and the right phase; memory bombs are refused by their estimate.
#include <gtest/gtest.h>

#include "support/param_errors.h"
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/blowup.h"
#include "core/param_reader.h"
#include "euler/drivers/euler_solvers.h"
#include "euler/smoke/smoke_solver.h"
#include "harness/solver.h"

namespace lumiflow::euler {
namespace {

const std::filesystem::path kScenes = std::filesystem::path(LUMIFLOW_SOURCE_DIR) / "experiments/scenes/euler";

// A scratch directory for scene files, removed at the end of the test.
class SceneDir {
 public:
  SceneDir() : dir_(std::filesystem::temp_directory_path() / ("lumiflow_euler_robustness_" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(dir_);
  }
  ~SceneDir() { std::filesystem::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  const std::filesystem::path& path() const { return dir_; }

 private:
  std::filesystem::path dir_;
};

std::string plume_scene(const std::string& size = "[20, 20]", const std::string& source = R"({"cell": [5, 0], "velocity": [0, 1]})") {
  return R"({"dim": 2, "size": )" + size + R"(, "cell_size": 0.5, "sources": [)" + source + "]}";
}


// 1. Counts: steps (2^32 + 1 wrapped before the core's range check; 2e9 steps of series rows
// were accepted), iterations, warm-up steps.
TEST(EulerRobustness, CountsAreLimited) {
  SceneDir d;
  const std::string sc = d.write("plume.json", plume_scene());
  testing::expect_param_error(smoke_solver_info(), {{"scene", sc}, {"steps", 4294967297LL}}, "/params/steps", "expected an integer in");
  testing::expect_param_error(smoke_solver_info(), {{"scene", sc}, {"steps", 2000000000}}, "/params/steps", "[1, 100000000]");
  testing::expect_param_error(smoke_solver_info(), {{"scene", sc}, {"projection", {{"max_iterations", 2000000000}}}},
               "/params/projection/max_iterations", "1000000");
  testing::expect_param_error(smoke_solver_info(), {{"scene", sc}, {"thread_counts", Json::array({1, 2, 1, 2, 1, 2, 1, 2, 1, 2, 1, 2, 1, 2, 1, 2, 1})}},
               "/params/thread_counts", "at most 16");
  testing::expect_param_error(poisson_scaling_solver_info(), {{"warmup_steps", 1000000000}}, "/params/warmup_steps", "[1, 100000]");
  testing::expect_param_error(poisson_scaling_solver_info(), {{"max_iterations", 2000000000}}, "/params/max_iterations", "[1, 1000000]");
}

// 2. Non-physical inputs: refused by their limits, and within them a runaway or a non-finite
// field stops the run with the step and the phase where it shows.
TEST(EulerRobustness, NonPhysicalInputsAreRefusedOrDetected) {
  SceneDir d;
  const std::string sc = d.write("plume.json", plume_scene());
  testing::expect_param_error(smoke_solver_info(), {{"scene", sc}, {"beta", 1e300}}, "/params/beta", "at most 1e6");
  testing::expect_param_error(smoke_solver_info(), {{"scene", sc}, {"alpha", -1e300}}, "/params/alpha", "at most 1e6");
  testing::expect_param_error(smoke_solver_info(), {{"scene", sc}, {"max_speed", 1e300}}, "/params/max_speed", "at most 1e8");
  testing::expect_param_error(smoke_solver_info(), {{"scene", sc}, {"dt", 1e300}}, "/params/dt", "at most 1e3");
  const std::string huge_cells = d.write("huge_cells.json", R"({"dim": 2, "size": [20, 20], "cell_size": 1e300})");
  EXPECT_EQ(testing::param_error_of(smoke_solver_info(), {{"scene", huge_cells}}).pointer(), "/cell_size");
  const std::string hot = d.write("hot.json", plume_scene("[20, 20]", R"({"cell": [5, 0], "temperature": 1e300})"));
  EXPECT_EQ(testing::param_error_of(smoke_solver_info(), {{"scene", hot}}).pointer(), "/sources/0/temperature");
  // A source faster than max_speed is the scene's error, not a blow-up in the buoyancy.
  const std::string fast = d.write("fast.json", plume_scene("[20, 20]", R"({"cell": [5, 0], "velocity": [0, 5e4]})"));
  const ParamError e = testing::param_error_of(smoke_solver_info(), {{"scene", fast}});
  EXPECT_EQ(e.pointer(), "/sources/0/velocity") << e.what();
  EXPECT_EQ(e.file(), std::filesystem::path(fast)) << e.what();

  // Huge buoyancy within the limits: a blow-up in the buoyancy phase at step 0, with a short message.
  SmokeParams strong;
  strong.beta = 1e6;
  strong.dt = 0.1;  // the face above the source gains dt β T/2 = 5e4 > max_speed
  SmokeSolver<2> s(seed_scene<2>({16, 16}), strong);
  try {
    s.step();
    FAIL() << "no blow-up";
  } catch (const BlowUpError& b) {
    EXPECT_EQ(b.phase(), "buoyancy");
    EXPECT_EQ(b.step(), 0);
    EXPECT_LT(std::string(b.what()).size(), 120u) << b.what();
  }
  // A non-finite temperature that no buoyancy reads (α = β = 0) went on unnoticed: it is
  // caught after the scalar advection.
  SmokeParams still;
  still.alpha = still.beta = 0;
  SmokeSolver<2> n(seed_scene<2>({16, 16}), still);
  n.grid().temperature({5, 5}) = std::nan("");
  try {
    n.step();
    FAIL() << "no blow-up";
  } catch (const BlowUpError& b) {
    EXPECT_EQ(b.phase(), "advect_scalars");
    EXPECT_EQ(b.step(), 0);
  }
}

// 3. Memory bombs: a grid of 2e8 × 1, of 40000², thousands of frames. Refused by a count limit
// or by the estimate, which names the scene's "size" (the estimate of a 64³ case, 72 MB, was
// within 5 % of the run's peak resident memory, 75 MB, when it was written).
TEST(EulerRobustness, MemoryIsEstimated) {
  SceneDir d;
  const std::string line = d.write("line.json", plume_scene("[200000000, 1]", R"({"cell": [0, 0]})"));
  testing::expect_param_error(smoke_solver_info(), {{"scene", line}}, "/size", "at most 65536 cells per axis");
  const std::string big = d.write("big.json", plume_scene("[40000, 40000]"));
  const MemoryEstimate m = testing::validate_params(smoke_solver_info(), {{"scene", big}, {"steps", 1}});
  EXPECT_GT(m.total(), 100e9);
  ASSERT_NE(m.largest(), nullptr);
  EXPECT_EQ(m.largest()->pointer, "/size");
  const MemoryEstimate cube = testing::validate_params(smoke_solver_info(), {{"scene", (kScenes / "cube3d_64.json").string()},
                                                             {"steps", 3}, {"volume_render", false}});
  EXPECT_GT(cube.total(), 40e6);
  EXPECT_LT(cube.total(), 150e6);
  const std::string sc = d.write("plume.json", plume_scene("[100, 100]"));
  Json frames = Json::array();
  for (int f = 1; f <= 10000; ++f) frames.push_back(f);
  const double few = testing::validate_params(smoke_solver_info(), {{"scene", sc}, {"steps", 10000}}).total();
  const double lots = testing::validate_params(smoke_solver_info(), {{"scene", sc}, {"steps", 10000}, {"frames", frames}}).total();
  EXPECT_GT(lots - few, 9999 * 100.0 * 100 * 12 * 0.99);  // an RGB float image per frame
  const MemoryEstimate scaling = testing::validate_params(poisson_scaling_solver_info(), {{"dim", 3}, {"sizes_3d", {256}}});
  EXPECT_GT(scaling.total(), 1e9);
  EXPECT_EQ(scaling.largest()->pointer, "/params/sizes_3d");
}

// 4. Errors inside a scene file name the file and the pointer inside it (they used to be
// folded into "/scene: in plume.json at /size: ..." of the spec); a syntax error names the line.
TEST(EulerRobustness, SceneFileErrorsNameTheFile) {
  SceneDir d;
  const std::string zero = d.write("zero.json", R"({"dim": 2, "size": [0, 10]})");
  const ParamError e = testing::param_error_of(smoke_solver_info(), {{"scene", zero}});
  EXPECT_EQ(e.pointer(), "/size") << e.what();
  EXPECT_EQ(e.file(), std::filesystem::path(zero)) << e.what();
  const std::string typo = d.write("typo.json", R"({"dim": 2, "size": [10, 10], "colour": 1})");
  EXPECT_EQ(testing::param_error_of(smoke_solver_info(), {{"scene", typo}}).pointer(), "/colour");
  const std::string broken = d.write("broken.json", "{\"dim\": 2,\n\"size\": [10, }");
  const ParamError s = testing::param_error_of(smoke_solver_info(), {{"scene", broken}});
  EXPECT_EQ(s.file(), std::filesystem::path(broken)) << s.what();
  EXPECT_NE(s.message().find("line 2"), std::string::npos) << s.what();
  const std::string inside = d.write("inside.json", R"({"dim": 2, "size": [10, 10], "sources": [{"cell": [3, 3]}],
                                                        "solids": [{"lo": [2, 2], "hi": [4, 4]}]})");
  EXPECT_EQ(testing::param_error_of(smoke_solver_info(), {{"scene", inside}}).pointer(), "/sources/0/cell");
  // The scene is the case's dependency (its content is part of the case id).
  const Json ok{{"scene", (kScenes / "plate2d.json").string()}};
  ParamReader r(ok, "/params");
  smoke_solver_info().validate(r);
  ASSERT_EQ(r.dependencies().size(), 1u);
  EXPECT_EQ(r.dependencies()[0].filename(), "plate2d.json");
}

// Runs a case of euler_smoke as the harness does; returns its outputs.
harness::CaseOutputs run_case(const Json& params, const std::filesystem::path& dir) {
  harness::CaseOutputs out;
  harness::Progress progress(false);
  harness::CaseContext ctx{1, 0, "quick", dir, out, progress};
  ParamReader r(params, "/params", dir);
  smoke_solver_info().run(r, ctx);
  return out;
}

// 5. Other hostile values: a frame listed twice stopped every later frame (and the last
// step's) from being written; empty and repeated lists of the scaling driver; degenerate grids
// of one cell on an axis run.
TEST(EulerRobustness, DegenerateInputs) {
  SceneDir d;
  const std::string sc = d.write("plume.json", plume_scene("[8, 8]", R"({"cell": [2, 0], "velocity": [0, 1]})"));
  const harness::CaseOutputs out = run_case({{"scene", sc}, {"steps", 3}, {"frames", {2, 2}}}, d.path());
  EXPECT_EQ(out.images().count("density_2"), 1u);
  EXPECT_EQ(out.images().count("density_3"), 1u);
  testing::expect_param_error(poisson_scaling_solver_info(), {{"sizes", Json::array()}}, "/params/sizes", "non-empty list");
  testing::expect_param_error(poisson_scaling_solver_info(), {{"sizes", {32, 32}}}, "/params/sizes", "distinct");
  testing::expect_param_error(poisson_scaling_solver_info(), {{"solvers", {"cg", "cg"}}}, "/params/solvers", "distinct");
  for (const char* size : {"[1, 1]", "[1, 12]", "[12, 1]"}) {
    const std::string thin = d.write("thin.json", plume_scene(size, R"({"cell": [0, 0], "velocity": [0, 1]})"));
    EXPECT_NO_THROW(run_case({{"scene", thin}, {"steps", 3}}, d.path())) << size;
  }
  const std::string cube = d.write("cube.json", R"({"dim": 3, "size": [1, 1, 1], "sources": [{"cell": [0, 0, 0], "velocity": [0, 0, 1]}]})");
  EXPECT_NO_THROW(run_case({{"scene", cube}, {"steps", 2}, {"camera", {{"width", 16}, {"height", 16}}}}, d.path()));
}

}  // namespace
}  // namespace lumiflow::euler
