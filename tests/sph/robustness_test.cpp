// Hostile parameters found by fuzzing the SPH drivers: each is refused before the run with a
// ParamError naming the key (and the file that holds it), or the run stops with a
// BlowUpError naming the step and the right phase; memory bombs are refused by their estimate.
#include <gtest/gtest.h>

#include "support/param_errors.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "core/blowup.h"
#include "core/param_reader.h"
#include "harness/solver.h"
#include "view/particle_render.h"
#include "sph/drivers/scene_params.h"
#include "sph/drivers/sph_solvers.h"
#include "sph/wcsph/wcsph.h"

namespace lumiflow::sph {

using namespace lumiflow::view;  // the renders of solvers/view
namespace {

const std::filesystem::path kScenes = std::filesystem::path(LUMIFLOW_SOURCE_DIR) / "experiments/scenes/sph";

// The memory the case would need.
double validate(const harness::SolverInfo& solver, const Json& params) {
  return testing::validate_params(solver, params).total();
}

std::string scene(const std::string& name) { return (kScenes / name).string(); }

// 1. dts [1e-20] made ceil(t_end/dt) overflow the step count: the try simulated nothing and
// was reported stable. Step counts are range-checked before they are formed.
TEST(SphRobustness, StepCountsAreRangeChecked) {
  testing::expect_param_error(wcsph_stability_solver(), {{"scene", scene("block2d_seed.json")}, {"dts", {1e-20}}}, "/params/dts",
               "steps");
  testing::expect_param_error(wcsph_run_solver(), {{"scene", scene("block2d_seed.json")}, {"dt", 1e-20}}, "/params/dt", "steps");
  // With the CFL rule the steps are at most cfl h / c0: a huge speed of sound is the culprit.
  testing::expect_param_error(wcsph_run_solver(),
               {{"scene", scene("dambreak2d_accurate.json")}, {"sound_speed", 1e6}, {"t_end", 100.0}},
               "/params/sound_speed", "CFL step");
  testing::expect_param_error(wcsph_run_solver(), {{"t_end", 1.0}, {"sample_every", 1e-12}}, "/params/sample_every",
               "sampling interval");
  testing::expect_param_error(wcsph_threads_solver(), {{"steps", 2000000000}}, "/params/steps", "[1, 100000000]");
  EXPECT_NO_THROW(validate(wcsph_stability_solver(), {{"scene", scene("block2d_seed.json")}, {"dts", {1e-4, 1e-3}}}));
}

// 2. Non-physical scales: gravity 1e308 made the energy limit infinite and the run ended
// "normally"; stiffness 1e30 likewise. They are refused, and the solver refuses to start
// with a non-finite energy limit.
TEST(SphRobustness, NonPhysicalScalesAreRefused) {
  testing::expect_param_error(wcsph_run_solver(), {{"gravity", {0.0, -1e308}}}, "/params/gravity", "at most 1e6");
  testing::expect_param_error(wcsph_run_solver(), {{"stiffness", 1e30}}, "/params/stiffness", "at most 1e12");
  testing::expect_param_error(wcsph_run_solver(), {{"pressure_scale", "sound_speed"}, {"sound_speed", 1e15}}, "/params/sound_speed",
               "at most");
  testing::expect_param_error(wcsph_run_solver(), {{"gamma", 1e4}}, "/params/gamma", "at most 20");
  testing::expect_param_error(wcsph_run_solver(), {{"kinetic_limit", 1e300}}, "/params/kinetic_limit", "at most 1e6");
  WcsphParams p;
  p.blocks = {{{-0.2, -0.2}, {0.2, 0.2}, {0.0, 0.0}}};
  p.gravity = {0.0, -1e308};
  EXPECT_THROW(Wcsph<2>(p, 0), std::invalid_argument);
}

// Within the limits, a run under a huge force blows up, and the runaway energy is reported in
// the phase that computed it ("integrate", not "accelerations").
TEST(SphRobustness, RunawayEnergyIsReportedInTheIntegratePhase) {
  WcsphParams p;
  p.spacing = 0.04;
  p.h = 0.08;
  p.gravity = {0.0, -1e6};
  Wcsph<2> s(p, 0);
  try {
    for (int k = 0; k < 100; ++k) s.step();
    FAIL() << "no blow-up";
  } catch (const BlowUpError& e) {
    EXPECT_EQ(e.phase(), "integrate") << e.what();
    EXPECT_LT(e.step(), 5);
    EXPECT_NE(e.cause().find("kinetic"), std::string::npos) << e.what();
    EXPECT_LT(std::string(e.what()).size(), 200u) << "numbers are printed short";
  }
}

// A non-finite velocity shows first in the accelerations (the viscosity term), and is
// reported there.
TEST(SphRobustness, NonFiniteAccelerationIsReportedInItsPhase) {
  WcsphParams p;
  p.blocks = {{{-0.2, -0.2}, {0.2, 0.2}, {0.0, 0.0}}};
  Wcsph<2> s(p, 0);
  s.fluid().v[7][0] = std::nan("");
  try {
    s.step();
    FAIL() << "no blow-up";
  } catch (const BlowUpError& e) {
    EXPECT_EQ(e.phase(), "accelerations") << e.what();
    EXPECT_EQ(e.step(), 0);
  }
}

// 3. Memory bombs: particle spacing 0.001 in the 3D scene (221 million particles), 10,000
// blocks, a huge container of wall particles. Each is refused by its estimate or a count limit,
// naming the key.
TEST(SphRobustness, MemoryIsEstimatedAndCountsAreLimited) {
  const Json fine{{"scene", scene("twoblocks3d_seed.json")}, {"spacing", 0.001}, {"h", 0.002}, {"t_end", 0.01}};
  {
    ParamReader r(fine, "/params");
    wcsph_run_solver().validate(r);
    const MemoryEstimate& m = r.memory_estimate();
    EXPECT_GT(m.total(), 50e9);
    ASSERT_NE(m.largest(), nullptr);
    EXPECT_EQ(m.largest()->pointer, "/params/spacing");
  }
  // The shipped scene as it is: a few MB, attributed to the scene file's own key.
  {
    const Json shipped{{"scene", scene("twoblocks3d_seed.json")}, {"t_end", 0.01}};
    ParamReader r(shipped, "/params");
    wcsph_run_solver().validate(r);
    const MemoryEstimate& m = r.memory_estimate();
    EXPECT_GT(m.total(), 1e6);
    EXPECT_LT(m.total(), 1e8);
    ASSERT_NE(m.largest(), nullptr);
    EXPECT_EQ(m.largest()->pointer, "/spacing");  // set in the scene, not in the experiment
  }
  Json blocks = Json::array();
  for (int i = 0; i < 10000; ++i)
    blocks.push_back({{"lo", {0.001 * i, 0.0}}, {"hi", {0.001 * i + 0.001, 0.001}}});
  testing::expect_param_error(wcsph_run_solver(),
               {{"blocks", blocks}, {"box_lo", {0.0, 0.0}}, {"box_hi", {11.0, 1.0}}, {"spacing", 0.001}, {"h", 0.002}},
               "/params/blocks", "at most");  // 1024 blocks (a spec's arrays are also bounded by the harness)
  // Frames are kept in memory until the case ends.
  const double few = validate(wcsph_run_solver(), {{"t_end", 1.0}, {"frames", {0.5}}, {"image_size", 2048}});
  Json many = Json::array();
  for (int i = 0; i < 1000; ++i) many.push_back(i * 1e-3);
  const double lots = validate(wcsph_run_solver(), {{"t_end", 1.0}, {"frames", many}, {"image_size", 2048}});
  EXPECT_GT(lots - few, 999 * 2048.0 * 2048 * 12 * 0.99);
  testing::expect_param_error(wcsph_run_solver(), {{"h", 0.04}, {"spacing", 0.002}}, "/params/h", "at most 10 particle spacings");
  testing::expect_param_error(wcsph_run_solver(), {{"walls", "particles"}, {"boundary_layers", 100000}}, "/params/boundary_layers",
               "at most 16");
}

// 4. An error inside a scene file names the file and the pointer inside it (it used to be
// blamed on the spec as "/paramsblock2d_seed.json:/stiffness"); a syntax error names the line.
TEST(SphRobustness, SceneFileErrorsNameTheFile) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "lumiflow_sph_robustness";
  std::filesystem::create_directories(dir);
  const std::filesystem::path bad = dir / "bad_scene.json", broken = dir / "broken_scene.json";
  std::ofstream(bad) << R"({"dim": 2, "stiffness": -1})";
  std::ofstream(broken) << "{\"dim\": 2,\n \"stiffness\": }";
  const ParamError e = testing::param_error_of(wcsph_run_solver(), {{"scene", bad.string()}});
  EXPECT_EQ(e.pointer(), "/stiffness") << e.what();
  EXPECT_EQ(e.file(), bad) << e.what();
  EXPECT_NE(e.message().find("positive stiffness"), std::string::npos) << e.what();
  const ParamError s = testing::param_error_of(wcsph_run_solver(), {{"scene", broken.string()}});
  EXPECT_EQ(s.file(), broken) << s.what();
  EXPECT_NE(s.message().find("line 2"), std::string::npos) << s.what();
  // The scene stays a dependency of the case (its content is part of the case id).
  const Json ok{{"scene", scene("block2d_seed.json")}};
  ParamReader r(ok, "/params");
  wcsph_run_solver().validate(r);
  ASSERT_EQ(r.dependencies().size(), 1u);
  EXPECT_EQ(r.dependencies()[0].filename(), "block2d_seed.json");
  std::filesystem::remove_all(dir);
}

// 5. Other hostile values that ran and gave silently wrong results or hung.
TEST(SphRobustness, DegenerateScenesAreParamErrors) {
  // Two identical blocks: coincident particles.
  testing::expect_param_error(wcsph_run_solver(),
               {{"blocks", {{{"lo", {0.0, 0.0}}, {"hi", {0.5, 0.5}}}, {{"lo", {0.0, 0.0}}, {"hi", {0.5, 0.5}}}}},
                {"box_lo", {0.0, 0.0}}, {"box_hi", {1.0, 1.0}}},
               "/params/blocks", "do not overlap");
  // Touching blocks are fine (the two-blocks scene).
  EXPECT_NO_THROW(validate(wcsph_run_solver(), {{"scene", scene("twoblocks3d_seed.json")}, {"t_end", 0.01}}));
  testing::expect_param_error(wcsph_run_solver(), {{"blocks", Json::array()}}, "/params/blocks", "at least one fluid block");
  // Frames out of order were written at the wrong times.
  testing::expect_param_error(wcsph_run_solver(), {{"t_end", 1.0}, {"frames", {0.5, 0.1}}}, "/params/frames", "ascending");
  testing::expect_param_error(wcsph_run_solver(), {{"t_end", 1.0}, {"report_times", {0.5, 0.1}}}, "/params/report_times", "ascending");
  // The framework walls clamp positions to [lo + h + eps, hi − h − eps].
  testing::expect_param_error(wcsph_run_solver(),
               {{"walls", "framework"}, {"box_lo", {0.0, 0.0}}, {"box_hi", {0.05, 1.0}},
                {"blocks", {{{"lo", {0.0, 0.0}}, {"hi", {0.05, 0.5}}}}}},
               "/params/box_hi", "wider than 2 (h + wall_eps)");
  testing::expect_param_error(wcsph_threads_solver(), {{"threads", 1000}}, "/params/threads", "[1, 256]");
  testing::expect_param_error(wcsph_stability_solver(), {{"dts", Json::array()}}, "/params/dts", "ascending list");
  testing::expect_param_error(wcsph_run_solver(), {{"blocks", {{{"lo", {-0.5, -0.5}}, {"hi", {0.5, 0.5}}, {"velocity", {1e9, 0.0}}}}}},
               "/params/blocks", "at most 1e4 m/s");
}

// A sphere whose bounding cube nearly touches the camera plane projects to coordinates beyond
// any int: its pixel rectangle is clamped before the conversion (undefined behaviour before,
// which UBSan reports), and the render goes on.
TEST(SphRobustness, SphereAtTheCameraPlaneIsClipped) {
  view::CameraDesc cam;
  cam.position = Vec3{0.0, 0.0, 0.0};
  cam.look_at = Vec3{0.0, 0.0, 1.0};
  cam.up = Vec3{0.0, 1.0, 0.0};
  cam.width = cam.height = 32;
  SplatShading shading;
  shading.container = false;
  const SplatImage img = splat_spheres({{Vec3{0.3, 0.0, 1.0}, 1.0 - 1e-13, Vec3(1.0)}}, cam, shading);
  EXPECT_EQ(img.image.width(), 32);
  EXPECT_EQ(img.particle.size(), 32u * 32u);
}

}  // namespace
}  // namespace lumiflow::sph
