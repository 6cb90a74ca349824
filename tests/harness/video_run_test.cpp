// The animation output end to end: `lumiflow run` on tiny SPH (2D, 3D) and smoke cases that set
// animation_frames writes <case>/motion.mp4 with one video frame per animation frame, lists it
// in DONE and the manifest, gives the same bytes for 1 and 2 threads, writes nothing without
// animation_frames, and fails naming the experiment, the output and scripts/install-deps.sh
// when ffmpeg is not on PATH.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/param_reader.h"
#include "core/read_file.h"
#include "support/shell.h"

namespace {

namespace fs = std::filesystem;
using lumiflow::Json;

using Result = lumiflow::testing::ShellResult;
using lumiflow::testing::shell;

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("lumiflow_video_run_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

const fs::path kScenes = fs::path(LUMIFLOW_SOURCE_DIR) / "experiments" / "scenes";

// A spec of one case with the animation output, written into `dir`.
fs::path write_spec(const fs::path& dir, const std::string& name, const std::string& solver, Json params,
                    const std::string& metric) {
  const Json spec = {{"name", name},
                     {"title", "a tiny animated case"},
                     {"reproduces", "new"},
                     {"solver", solver},
                     {"params", std::move(params)},
                     {"outputs", {{"metrics", {metric}}, {"animations", {"motion"}}}}};
  const fs::path file = dir / (name + ".json");
  std::ofstream(file) << spec.dump(2);
  return file;
}

Json sph_params(int animation_frames) {
  return {{"scene", (kScenes / "sph" / "block2d_seed.json").string()},
          {"spacing", 0.08}, {"h", 0.16}, {"t_end", 0.3}, {"image_size", 64},
          {"animation_frames", animation_frames}, {"animation_fps", 24}};
}

fs::path only_case(const fs::path& store, const std::string& experiment) {
  fs::path found;
  int n = 0;
  for (const auto& e : fs::directory_iterator(store / experiment))
    if (e.is_directory() && e.path().filename().string()[0] != '.') {
      found = e.path();
      ++n;
    }
  EXPECT_EQ(n, 1) << "cases in " << (store / experiment);
  return found;
}

std::string probe_frames_and_duration(const fs::path& video) {
  Result r = shell("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                   "stream=width,height,nb_read_frames,duration -of csv=p=0:nk=1 '" + video.string() + "'");
  EXPECT_EQ(r.status, 0) << "ffprobe failed (installed by scripts/install-deps.sh): " << r.output;
  while (!r.output.empty() && r.output.back() == '\n') r.output.pop_back();
  return r.output;
}

TEST(AnimationRun, AnSphCaseWritesItsVideoTheSameForOneAndTwoThreads) {
  const fs::path d = scratch("sph");
  const fs::path spec = write_spec(d, "tiny_motion", "wcsph_run", sph_params(12), "ke_max");
  const Result one = shell(std::string(LUMIFLOW_BINARY) + " run " + spec.string() + " --threads 1 --quiet --out " +
                           (d / "one").string());
  ASSERT_EQ(one.status, 0) << one.output;
  const Result two = shell(std::string(LUMIFLOW_BINARY) + " run " + spec.string() + " --threads 2 --quiet --out " +
                           (d / "two").string());
  ASSERT_EQ(two.status, 0) << two.output;
  const fs::path c1 = only_case(d / "one", "tiny_motion"), c2 = only_case(d / "two", "tiny_motion");
  ASSERT_TRUE(fs::exists(c1 / "motion.mp4"));
  // 12 frames at 24 per second; the 64-pixel frames enlarged to 256.
  EXPECT_EQ(probe_frames_and_duration(c1 / "motion.mp4"), "256,256,0.500000,12");
  EXPECT_TRUE(lumiflow::read_file(c1 / "motion.mp4") == lumiflow::read_file(c2 / "motion.mp4"))
      << "the videos of 1 and 2 threads differ";
  const Json done = Json::parse(lumiflow::read_file(c1 / "DONE"));
  EXPECT_TRUE(done["sha256"].contains("motion.mp4")) << done.dump();
  const Json manifest = Json::parse(lumiflow::read_file(c1 / "manifest.json"));
  const Json& m = manifest["animations"]["motion"];
  EXPECT_EQ(m["frames"], 12);
  EXPECT_EQ(m["fps"], 24);
  EXPECT_DOUBLE_EQ(m["t_first"].get<double>(), 0.0);
  EXPECT_NEAR(m["t_last"].get<double>(), 0.3, 0.01);  // the first step that reaches t_end
  EXPECT_FALSE(m["view"].get<std::string>().empty());
  fs::remove_all(d);
}

TEST(AnimationRun, A3dSphCaseShowsTheShadedRenderAtTheCamerasSize) {
  const fs::path d = scratch("sph3d");
  const Json params = {{"scene", (kScenes / "sph" / "twoblocks3d_seed.json").string()},
                       {"spacing", 0.1}, {"h", 0.2}, {"t_end", 0.1}, {"image_size", 32},
                       {"camera", {{"width", 64}, {"height", 48}}}, {"animation_frames", 6}};
  const fs::path spec = write_spec(d, "tiny_motion3d", "wcsph_run", params, "ke_max");
  const Result r = shell(std::string(LUMIFLOW_BINARY) + " run " + spec.string() + " --quiet --out " + (d / "s").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const fs::path c = only_case(d / "s", "tiny_motion3d");
  // The render camera's 64 × 48 (not the 32-pixel side view), enlarged four times.
  EXPECT_EQ(probe_frames_and_duration(c / "motion.mp4"), "256,192,0.200000,6");
  const Json m = Json::parse(lumiflow::read_file(c / "manifest.json"))["animations"]["motion"];
  EXPECT_NE(m["view"].get<std::string>().find("shaded spheres"), std::string::npos) << m.dump();
  fs::remove_all(d);
}

TEST(AnimationRun, WithoutAnimationFramesTheCaseWritesNoVideo) {
  const fs::path d = scratch("none");
  const fs::path spec = write_spec(d, "tiny_still", "wcsph_run", sph_params(0), "ke_max");
  const Result r = shell(std::string(LUMIFLOW_BINARY) + " run " + spec.string() + " --quiet --out " + (d / "s").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const fs::path c = only_case(d / "s", "tiny_still");
  EXPECT_FALSE(fs::exists(c / "motion.mp4"));
  EXPECT_TRUE(Json::parse(lumiflow::read_file(c / "manifest.json"))["animations"].empty());
  fs::remove_all(d);
}

TEST(AnimationRun, ASmokeCaseWritesOneVideoFramePerAnimationFrame) {
  const fs::path d = scratch("smoke");
  const Json params = {{"scene", (kScenes / "euler" / "plate2d.json").string()},
                       {"steps", 10}, {"frames", {10}}, {"animation_frames", 5}};
  const fs::path spec = write_spec(d, "tiny_smoke", "euler_smoke", params, "final_mass");
  const Result r = shell(std::string(LUMIFLOW_BINARY) + " run " + spec.string() + " --quiet --out " + (d / "s").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const fs::path c = only_case(d / "s", "tiny_smoke");
  // The 100² grid at one pixel per cell, enlarged three times; 5 frames at 30 per second.
  EXPECT_EQ(probe_frames_and_duration(c / "motion.mp4"), "300,300,0.166667,5");
  const Json m = Json::parse(lumiflow::read_file(c / "manifest.json"))["animations"]["motion"];
  EXPECT_EQ(m["frames"], 5);
  fs::remove_all(d);
}

TEST(AnimationRun, WithoutFfmpegTheCaseFailsNamingTheExperimentTheOutputAndTheInstaller) {
  const fs::path d = scratch("noffmpeg");
  const fs::path spec = write_spec(d, "tiny_motion", "wcsph_run", sph_params(12), "ke_max");
  const Result r = shell("env PATH=/nonexistent " + std::string(LUMIFLOW_BINARY) + " run " + spec.string() +
                         " --quiet --out " + (d / "s").string());
  EXPECT_NE(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("experiment tiny_motion"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("'motion'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("scripts/install-deps.sh"), std::string::npos) << r.output;
  // No case that looks complete, and nothing half-written left behind.
  std::error_code ec;
  for (const auto& e : fs::recursive_directory_iterator(d / "s", ec)) {
    EXPECT_NE(e.path().filename(), "DONE") << e.path();
    EXPECT_NE(e.path().extension(), ".mp4") << e.path();
  }
  fs::remove_all(d);
}

}  // namespace
