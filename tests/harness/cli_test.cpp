// End-to-end checks of the `lumiflow` command line: exit codes and messages.
#include <gtest/gtest.h>
#include <sched.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/read_file.h"
#include "core/param_reader.h"
#include "support/shell.h"

namespace {

namespace fs = std::filesystem;
using lumiflow::Json;

using Result = lumiflow::testing::ShellResult;
using lumiflow::testing::shell;

Result lumiflow_cli(const std::string& args) { return shell(std::string(LUMIFLOW_BINARY) + " " + args); }

const fs::path kFresnel = fs::path(LUMIFLOW_SOURCE_DIR) / "experiments" / "render" / "fresnel.json";

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("lumiflow_cli_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(Cli, VersionNamesTheCommit) {
  const Result r = lumiflow_cli("--version");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.output.find("lumiflow 0."), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("commit"), std::string::npos) << r.output;
}

// The field codecs are a plugin beside the executable: a copy of lumiflow without it refuses a
// spec that asks for EXR fields at validation, naming the plugin file, not a missing library.
TEST(Cli, AMissingFieldCodecsPluginIsNamedAtValidation) {
  const fs::path d = scratch("noplugin");
  fs::create_directories(d / "bin");
  fs::copy_file(LUMIFLOW_BINARY, d / "bin" / "lumiflow");
  fs::permissions(d / "bin" / "lumiflow", fs::perms::owner_all);
  Json spec = Json::parse(lumiflow::read_file(kFresnel));
  spec["outputs"]["fields"] = {"exr"};
  std::ofstream(d / "fresnel.json") << spec.dump();
  const Result r = shell((d / "bin" / "lumiflow").string() + " validate " + (d / "fresnel.json").string());
  const std::string& out = r.output;
  EXPECT_EQ(r.status, 2) << out;
  EXPECT_NE(out.find("/outputs/fields/0"), std::string::npos) << out;
  EXPECT_NE(out.find((d / "bin" / "liblumiflow_field_codecs.so").string() + ": no such file"), std::string::npos) << out;
  EXPECT_EQ(out.find("built without"), std::string::npos) << out;
  fs::remove_all(d);
}

TEST(Cli, BadSpecExitsWithTwoAndNamesFileAndPath) {
  const fs::path d = scratch("bad");
  Json spec = Json::parse(lumiflow::read_file(kFresnel));
  spec["sweep"] = {{"samples", {91, "many"}}};
  std::ofstream(d / "fresnel.json") << spec.dump();
  const Result r = lumiflow_cli("run " + (d / "fresnel.json").string() + " --out " + (d / "results").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find((d / "fresnel.json").string()), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("/sweep/samples/1"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("expected an integer"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "results")) << "nothing may run when a spec is bad";
}

TEST(Cli, RunThenSkipThenValidateAndPlan) {
  const fs::path d = scratch("run");
  const std::string out = " --out " + (d / "results").string() + " --quiet";
  Result r = lumiflow_cli("run " + kFresnel.string() + out);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("1 computed"), std::string::npos) << r.output;
  r = lumiflow_cli("run " + kFresnel.string() + out);
  EXPECT_NE(r.output.find("skipped"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("0 computed, 1 skipped"), std::string::npos) << r.output;
  r = lumiflow_cli("validate " + kFresnel.string());
  EXPECT_EQ(r.status, 0) << r.output;
  r = lumiflow_cli("plan " + kFresnel.string());
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("--case default"), std::string::npos) << r.output;
}

TEST(Cli, GoldenUpdateRewritesOnlyFailingOrMissing) {
  const fs::path d = scratch("golden");
  const std::string opts = " --golden-dir " + (d / "golden").string() + " --out " + (d / "results").string() + " --quiet";
  Result r = lumiflow_cli("golden check " + kFresnel.string() + opts);
  EXPECT_EQ(r.status, 1) << r.output;  // a missing golden is a failure
  EXPECT_NE(r.output.find("golden missing"), std::string::npos) << r.output;
  r = lumiflow_cli("golden update " + kFresnel.string() + opts);
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("new golden"), std::string::npos) << r.output;
  r = lumiflow_cli("golden check " + kFresnel.string() + opts);
  EXPECT_EQ(r.status, 0) << r.output;
  r = lumiflow_cli("golden update " + kFresnel.string() + opts);
  EXPECT_NE(r.output.find("0 golden record(s) rewritten"), std::string::npos) << r.output;
  // Perturb the approved value: check fails, update rewrites it and says what changed.
  const fs::path g = d / "golden" / "fresnel" / "default.json";
  Json golden = Json::parse(lumiflow::read_file(g));
  golden["metrics"]["R_normal"]["value"] = 0.05;
  std::ofstream(g) << golden.dump();
  r = lumiflow_cli("golden check " + kFresnel.string() + opts);
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("FAIL metric R_normal"), std::string::npos) << r.output;
  r = lumiflow_cli("golden update " + kFresnel.string() + opts);
  EXPECT_NE(r.output.find("R_normal: 0.050000000000000003 -> 0.040000000000000008"), std::string::npos) << r.output;
}

TEST(Cli, ListShowsTheShippedFresnelExperiment) {
  const Result r = lumiflow_cli("list --experiments " + (fs::path(LUMIFLOW_SOURCE_DIR) / "experiments").string());
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("fresnel.json"), std::string::npos) << r.output;
}


TEST(Cli, BadArgumentsAreClearErrorsNotCrashes) {
  const fs::path d = scratch("args");
  Result r = lumiflow_cli("run " + kFresnel.string() + " --out ''");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--out: expected a run store directory"), std::string::npos) << r.output;
  r = lumiflow_cli("run " + kFresnel.string() + " --threads 100000 --out " + (d / "r").string());  // crashed in libgomp
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("not in range 0 to 256"), std::string::npos) << r.output;
  r = lumiflow_cli("run " + kFresnel.string() + " --threads -1");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_LT(r.output.size(), 200u) << r.output;  // no 309-digit bound
  EXPECT_FALSE(fs::exists(d / "r"));
  fs::create_directories(d / "empty");
  r = lumiflow_cli("validate " + (d / "empty").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("the directory has none"), std::string::npos) << r.output;
  r = lumiflow_cli("validate /dev/zero");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("not a regular file"), std::string::npos) << r.output;
  r = lumiflow_cli("validate " + (d / "missing.json").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("does not exist"), std::string::npos) << r.output;
}

TEST(Cli, ValidateChecksEveryScale) {
  const fs::path d = scratch("scales");
  Json spec = Json::parse(lumiflow::read_file(kFresnel));
  spec["scales"]["full"]["params"]["samples"] = -5;  // valid at quick, not at full
  std::ofstream(d / "fresnel.json") << spec.dump();
  Result r = lumiflow_cli("validate " + (d / "fresnel.json").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("/scales/full/params/samples"), std::string::npos) << r.output;
  r = lumiflow_cli("validate " + (d / "fresnel.json").string() + " --scale quick");
  EXPECT_EQ(r.status, 0) << r.output;
}

TEST(Cli, MaxMemoryRefusesACaseBeforeItRuns) {
  const fs::path d = scratch("memory");
  const Result r = lumiflow_cli("run " + kFresnel.string() + " --max-memory 0.000001 --out " + (d / "r").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("over the memory limit of"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "r"));
}

TEST(Cli, VerifyFindsATamperedCase) {
  const fs::path d = scratch("verify");
  const std::string out = " --out " + (d / "results").string();
  ASSERT_EQ(lumiflow_cli("run " + kFresnel.string() + out + " --quiet").status, 0);
  Result r = lumiflow_cli("verify" + out);
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("1 complete, 0 tampered"), std::string::npos) << r.output;
  for (const auto& c : fs::directory_iterator(d / "results" / "fresnel"))
    std::ofstream(c.path() / "fresnel.csv", std::ios::app) << "0,0,0\n";
  r = lumiflow_cli("verify" + out);
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("TAMPERED"), std::string::npos) << r.output;
}


TEST(Cli, ABusyCoreLowersTheDefaultThreadsAndMakesExtraThreadsWaitPassively) {
  if (sysconf(_SC_NPROCESSORS_ONLN) != 2) GTEST_SKIP() << "written for a two-core machine";
  const fs::path d = scratch("busy");
  // Another session's busy loop on CPU 1, as another user's process would be.
  const pid_t spinner = fork();
  ASSERT_GE(spinner, 0);
  if (spinner == 0) {
    setsid();
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(1, &one);
    sched_setaffinity(0, sizeof one, &one);
    volatile unsigned long spins = 0;
    while (true) spins = spins + 1;  // a busy core until the parent kills it
  }
  usleep(200000);
  const std::string out = " --out " + (d / "results").string() + " --force --quiet";
  const Result automatic = lumiflow_cli("run " + kFresnel.string() + out);
  const Result forced = lumiflow_cli("run " + kFresnel.string() + out + " --threads 2");
  kill(spinner, SIGKILL);
  waitpid(spinner, nullptr, 0);
  EXPECT_EQ(automatic.status, 0) << automatic.output;
  EXPECT_NE(automatic.output.find("running on 1 thread(s)"), std::string::npos) << automatic.output;
  EXPECT_EQ(forced.status, 0) << forced.output;
  EXPECT_NE(forced.output.find("waiting threads sleep instead of spinning"), std::string::npos) << forced.output;
}

}  // namespace
