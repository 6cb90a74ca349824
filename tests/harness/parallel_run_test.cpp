// `lumiflow run --jobs N` and many processes on one run store, end to end: the same bits and
// the same log as one case at a time (with field outputs too), every case computed exactly
// once however many processes share the store, stale locks broken, a read-only store refused
// clearly, and `plan` in its formats with the expected run times from the store.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "core/param_reader.h"
#include "core/read_file.h"
#include "harness/store_lock.h"

namespace {

namespace fs = std::filesystem;
using lumiflow::Json;
using lumiflow::read_file;

struct Result {
  int status;
  std::string output;  // stdout and stderr
};

Result shell(const std::string& cmd) {
  FILE* pipe = popen((cmd + " 2>&1").c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), pipe)) out += buf.data();
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

Result lumiflow_cli(const std::string& args) { return shell(std::string(LUMIFLOW_BINARY) + " " + args); }

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("lumiflow_jobs_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d / "render");
  return d;
}

// The shipped Fresnel curve swept over `n` refractive indices: small, quick cases.
fs::path fresnel_sweep(const fs::path& dir, int n, int samples = 91) {
  Json spec = Json::parse(read_file(fs::path(LUMIFLOW_SOURCE_DIR) / "experiments" / "render" / "fresnel.json"));
  Json iors = Json::array();
  for (int i = 0; i < n; ++i) iors.push_back(1.1 + 0.1 * i);
  spec["sweep"] = {{"ior", iors}};
  spec["scales"]["quick"]["params"]["samples"] = samples;
  const fs::path file = dir / "render" / "fresnel.json";
  std::ofstream(file) << spec.dump(2);
  return file;
}

int count_lines_starting(const std::string& text, const std::string& prefix) {
  std::istringstream in(text);
  int n = 0;
  for (std::string line; std::getline(in, line);) n += line.rfind(prefix, 0) == 0;
  return n;
}

// The case lines of a run log without their times.
std::vector<std::string> case_lines(const std::string& log) {
  std::vector<std::string> out;
  std::istringstream in(log);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("done ", 0) == 0 || line.rfind("skipped ", 0) == 0 || line.rfind("FAILED ", 0) == 0 ||
        line.rfind("artifact ", 0) == 0)
      out.push_back(std::regex_replace(line, std::regex(" in [0-9.]+ s"), ""));
  return out;
}

// Each case's result files (not timings or manifest) and their SHA-256, from its DONE.
std::map<std::string, std::string> result_bits(const fs::path& store) {
  std::map<std::string, std::string> out;
  for (const auto& exp : fs::directory_iterator(store))
    for (const auto& c : fs::directory_iterator(exp.path())) {
      if (c.path().filename().string().front() == '.') continue;
      const Json done = Json::parse(read_file(c.path() / "DONE"));
      for (const auto& [file, sha] : done["sha256"].items())
        if (file != "timings.json" && file != "manifest.json")
          out[exp.path().filename().string() + "/" + c.path().filename().string() + "/" + file] = sha;
    }
  return out;
}

TEST(Jobs, ZeroOrNegativeIsAClearError) {
  const fs::path d = scratch("zero");
  const fs::path spec = fresnel_sweep(d, 2);
  for (const std::string jobs : {"0", "-3"}) {
    const Result r = lumiflow_cli("run " + spec.string() + " --out " + (d / "store").string() + " --jobs " + jobs);
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("--jobs: expected the number of cases to run at once, at least 1, got " + jobs),
              std::string::npos)
        << r.output;
  }
  EXPECT_FALSE(fs::exists(d / "store"));
}

TEST(Jobs, TwoAtOnceGiveTheBitsAndTheLogOfOneAtATime) {
  const fs::path d = scratch("bits");
  const fs::path spec = fresnel_sweep(d, 6);
  const Result serial = lumiflow_cli("run " + spec.string() + " --out " + (d / "one").string() + " --jobs 1 --quiet");
  const Result parallel = lumiflow_cli("run " + spec.string() + " --out " + (d / "two").string() + " --jobs 2 --quiet");
  ASSERT_EQ(serial.status, 0) << serial.output;
  ASSERT_EQ(parallel.status, 0) << parallel.output;
  EXPECT_EQ(case_lines(serial.output), case_lines(parallel.output)) << serial.output << parallel.output;
  EXPECT_EQ(count_lines_starting(parallel.output, "done "), 6) << parallel.output;
  const auto one = result_bits(d / "one"), two = result_bits(d / "two");
  EXPECT_EQ(one.size(), 12u);  // metrics and the series of each case
  EXPECT_EQ(one, two);
  // A second run skips every case, in the same order.
  const Result again = lumiflow_cli("run " + spec.string() + " --out " + (d / "two").string() + " --jobs 2 --quiet");
  EXPECT_NE(again.output.find("0 computed, 6 skipped"), std::string::npos) << again.output;
}

// A spec that asks for EXR fields needs the field codecs plugin, whose logging library starts
// threads: only the workers load it, where they write the files, and the run forks them.
TEST(Jobs, ARunThatWritesExrFieldsGivesTheBitsAndTheLogOfOneAtATime) {
  const fs::path d = scratch("exr");
  const fs::path spec = fs::path(LUMIFLOW_SOURCE_DIR) / "experiments" / "render" / "whitted_cornell.json";
  const Result serial = lumiflow_cli("run " + spec.string() + " --out " + (d / "one").string() + " --jobs 1 --quiet");
  const Result parallel = lumiflow_cli("run " + spec.string() + " --out " + (d / "two").string() + " --jobs 2 --quiet");
  ASSERT_EQ(serial.status, 0) << serial.output;
  ASSERT_EQ(parallel.status, 0) << parallel.output;
  EXPECT_EQ(case_lines(serial.output), case_lines(parallel.output)) << serial.output << parallel.output;
  const auto one = result_bits(d / "one");
  EXPECT_EQ(std::count_if(one.begin(), one.end(), [](const auto& f) { return f.first.ends_with(".exr"); }), 2)
      << "an OpenEXR image of each case";
  EXPECT_EQ(one, result_bits(d / "two"));
}

TEST(Jobs, ForceRecomputesTheSharedArtifactOnceInARunThatWritesExrFields) {
  const fs::path d = scratch("force_exr");
  const fs::path experiments = fs::path(LUMIFLOW_SOURCE_DIR) / "experiments";
  Json spec = Json::parse(read_file(experiments / "render" / "roulette.json"));
  spec.erase("$schema");
  spec["params"]["scene"] = (experiments / "render" / spec["params"]["scene"].get<std::string>()).lexically_normal().string();
  spec["outputs"]["fields"] = {"exr"};  // its workers load the field codecs plugin
  const fs::path file = d / "render" / "roulette.json";
  std::ofstream(file) << spec.dump(2);
  const std::string run = "run " + file.string() + " --out " + (d / "store").string() + " --jobs 2 --quiet";
  ASSERT_EQ(lumiflow_cli(run).status, 0);
  const Result forced = lumiflow_cli(run + " --force");
  ASSERT_EQ(forced.status, 0) << forced.output;
  const auto lines = case_lines(forced.output);
  ASSERT_FALSE(lines.empty()) << forced.output;
  EXPECT_NE(lines.front().find("] computed for roulette"), std::string::npos) << forced.output;
  EXPECT_EQ(count_lines_starting(forced.output, "artifact "), 1) << forced.output;
  EXPECT_NE(forced.output.find("8 computed, 0 skipped (complete), 0 failed"), std::string::npos) << forced.output;
}

TEST(Jobs, AFailedCaseFailsAsInASerialRun) {
  const fs::path d = scratch("failed");
  const fs::path spec = fresnel_sweep(d, 2);
  Json s = Json::parse(read_file(spec));
  s["outputs"]["metrics"].push_back("no_such_metric");  // found missing only after the run
  std::ofstream(spec) << s.dump(2);
  const Result serial = lumiflow_cli("run " + spec.string() + " --out " + (d / "one").string() + " --jobs 1 --quiet");
  const Result parallel = lumiflow_cli("run " + spec.string() + " --out " + (d / "two").string() + " --jobs 2 --quiet");
  EXPECT_EQ(serial.status, 1) << serial.output;
  EXPECT_EQ(parallel.status, 1) << parallel.output;
  // The same lines (the notes about busy cores depend on the moment).
  const std::regex note("note: [^\n]*\n");
  EXPECT_EQ(std::regex_replace(serial.output, note, ""), std::regex_replace(parallel.output, note, ""));
  EXPECT_EQ(count_lines_starting(parallel.output, "FAILED  fresnel/ior="), 2) << parallel.output;
  EXPECT_NE(parallel.output.find("error: fresnel/ior=1.1: the solver did not produce the declared outputs: metric "
                                 "no_such_metric"),
            std::string::npos)
      << parallel.output;
}

TEST(Jobs, TheSharedArtifactComesFirstAndOnce) {
  const fs::path d = scratch("artifact");
  const fs::path spec = fs::path(LUMIFLOW_SOURCE_DIR) / "experiments" / "render" / "roulette.json";
  const Result r = lumiflow_cli("run " + spec.string() + " --out " + (d / "store").string() + " --jobs 2 --quiet");
  ASSERT_EQ(r.status, 0) << r.output;
  const auto lines = case_lines(r.output);
  ASSERT_FALSE(lines.empty()) << r.output;
  EXPECT_EQ(lines.front().rfind("artifact _artifacts/", 0), 0u) << r.output;
  EXPECT_EQ(count_lines_starting(r.output, "artifact "), 1) << r.output;
  EXPECT_NE(r.output.find("8 computed, 0 skipped (complete), 0 failed"), std::string::npos) << r.output;
}

TEST(Jobs, SeveralProcessesOnOneStoreComputeEachCaseOnce) {
  const fs::path d = scratch("many");
  const int cases = 12;
  const fs::path spec = fresnel_sweep(d, cases, 20000);
  const fs::path store = d / "store";
  // Four runs at once, two of them with two jobs each.
  std::vector<pid_t> children;
  for (int p = 0; p < 4; ++p) {
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      const std::string cmd = std::string(LUMIFLOW_BINARY) + " run " + spec.string() + " --out " + store.string() +
                              (p % 2 ? " --jobs 2" : " --jobs 1") + " --quiet > " + (d / ("log" + std::to_string(p))).string() +
                              " 2>&1";
      _exit(std::system(cmd.c_str()) == 0 ? 0 : 1);
    }
    children.push_back(child);
  }
  for (pid_t c : children) {
    int status = 0;
    waitpid(c, &status, 0);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  }
  int computed = 0, skipped = 0;
  std::string logs;
  for (int p = 0; p < 4; ++p) {
    const std::string log = read_file(d / ("log" + std::to_string(p)));
    logs += log;
    computed += count_lines_starting(log, "done ");
    skipped += count_lines_starting(log, "skipped ");
  }
  EXPECT_EQ(computed, cases) << "every case computed exactly once:\n" << logs;
  EXPECT_EQ(skipped, 3 * cases) << logs;
  const Result verify = lumiflow_cli("verify --out " + store.string());
  EXPECT_EQ(verify.status, 0) << verify.output;
  EXPECT_NE(verify.output.find("cases: 12 complete, 0 tampered, 0 incomplete"), std::string::npos) << verify.output;
  for (const auto& e : fs::directory_iterator(store / "fresnel"))
    EXPECT_NE(e.path().filename().string().front(), '.') << "nothing left behind: " << e.path();
}

TEST(Jobs, AStaleLockOfADeadProcessIsBrokenWithAMessage) {
  const fs::path d = scratch("stale");
  const fs::path spec = fresnel_sweep(d, 1);
  const fs::path store = d / "store";
  const Result plan = lumiflow_cli("plan " + spec.string() + " --out " + store.string() + " --format json");
  ASSERT_EQ(plan.status, 0) << plan.output;
  const std::string id = Json::parse(plan.output)["cases"][0]["id"];
  const pid_t child = fork();
  if (child == 0) _exit(0);
  waitpid(child, nullptr, 0);  // its pid is now free
  fs::create_directories(store / "fresnel");
  std::ofstream(store / "fresnel" / (".lock-" + id))
      << Json{{"host", lumiflow::harness::lock_host_name()}, {"pid", child}, {"started_utc", "2026-01-01T00:00:00Z"}}.dump();
  const Result r = lumiflow_cli("run " + spec.string() + " --out " + store.string() + " --quiet");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("warning: broke the stale lock of " + id + " (host " + lumiflow::harness::lock_host_name() +
                          ", pid " + std::to_string(child) + ", since 2026-01-01T00:00:00Z): that process is gone"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("1 computed"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(store / "fresnel" / (".lock-" + id)));
}

TEST(Jobs, ALiveLockIsSkippedWhenAskedTo) {
  const fs::path d = scratch("skip");
  const fs::path spec = fresnel_sweep(d, 1);
  const fs::path store = d / "store";
  const std::string id = Json::parse(lumiflow_cli("plan " + spec.string() + " --out " + store.string() + " --format json").output)["cases"][0]["id"];
  fs::create_directories(store / "fresnel");
  std::ofstream(store / "fresnel" / (".lock-" + id))
      << Json{{"host", lumiflow::harness::lock_host_name()}, {"pid", getpid()}, {"started_utc", "2026-01-01T00:00:00Z"}}.dump();
  const Result r = lumiflow_cli("run " + spec.string() + " --out " + store.string() + " --quiet --if-locked skip");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("being computed by another run (host " + lumiflow::harness::lock_host_name() + ", pid " +
                          std::to_string(getpid())),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("0 computed, 1 skipped"), std::string::npos) << r.output;
}

TEST(Jobs, AReadOnlyStoreIsAClearError) {
  const fs::path d = scratch("readonly");
  const fs::path spec = fresnel_sweep(d, 1);
  const fs::path store = d / "store";
  fs::create_directories(store);
  fs::permissions(store, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                             fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec);
  fs::permissions(d, fs::perms::all);
  fs::permissions(d / "render", fs::perms::all);
  // Root writes anywhere; run as nobody then, whom the mode binds.
  const std::string as_user = geteuid() == 0 ? "setpriv --reuid=65534 --regid=65534 --clear-groups " : "";
  const Result r = shell(as_user + LUMIFLOW_BINARY + " run " + spec.string() + " --out " + store.string() + " --quiet");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("error: " + store.string() + ": expected a writable run store directory (--out), but a file "
                          "cannot be created in it (Permission denied)"),
            std::string::npos)
      << r.output;
  EXPECT_TRUE(fs::is_empty(store));
}

TEST(Plan, FormatsWithTheExpectedRunTimesFromTheStore) {
  const fs::path d = scratch("plan");
  const fs::path spec = fresnel_sweep(d, 3);
  const std::string store = " --out " + (d / "store").string();
  Result text = lumiflow_cli("plan " + spec.string() + store);
  ASSERT_EQ(text.status, 0) << text.output;
  EXPECT_EQ(count_lines_starting(text.output, LUMIFLOW_BINARY), 3) << text.output;
  EXPECT_NE(text.output.find("--case ior=1.1 --threads 1 --quiet  # expected unknown"), std::string::npos) << text.output;
  Json plan = Json::parse(lumiflow_cli("plan " + spec.string() + store + " --format json").output);
  ASSERT_EQ(plan["cases"].size(), 3u);
  EXPECT_TRUE(plan["cases"][0]["runtime_s"].is_null());
  EXPECT_FALSE(plan["cases"][0]["complete"].get<bool>());
  EXPECT_EQ(plan["cases"][0]["done"], (fs::absolute(d / "store") / "fresnel" / plan["cases"][0]["id"].get<std::string>() / "DONE").string());

  const Result first = lumiflow_cli("run " + spec.string() + store + " --jobs 1");
  EXPECT_NE(first.output.find("note: 3 case(s) to compute, one at a time; ETA unknown (3 of 3 never ran in this store)"),
            std::string::npos)
      << first.output;
  plan = Json::parse(lumiflow_cli("plan " + spec.string() + store + " --format json").output);
  EXPECT_TRUE(plan["cases"][0]["runtime_s"].is_number()) << plan.dump(2);
  EXPECT_TRUE(plan["cases"][0]["complete"].get<bool>());
  text = lumiflow_cli("plan " + spec.string() + store);
  EXPECT_EQ(text.output.find("unknown"), std::string::npos) << text.output;
  const Result forced = lumiflow_cli("run " + spec.string() + store + " --jobs 2 --force");
  EXPECT_NE(forced.output.find("note: 3 tasks to compute, 2 at once (1 thread(s) each); about "), std::string::npos)
      << forced.output;

  const Result slurm = lumiflow_cli("plan " + spec.string() + store + " --format slurm");
  EXPECT_NE(slurm.output.find("--dependency=afterok:$cases"), std::string::npos) << slurm.output;
  EXPECT_NE(slurm.output.find("--array=0-$((${#CASES[@]} - 1))"), std::string::npos) << slurm.output;
  EXPECT_EQ(shell("bash -n <<'EOF'\n" + slurm.output + "\nEOF").status, 0) << "the script parses";
  const Result snake = lumiflow_cli("plan " + spec.string() + store + " --format snakemake");
  EXPECT_EQ(count_lines_starting(snake.output, "rule case_fresnel_"), 3) << snake.output;
  EXPECT_EQ(count_lines_starting(snake.output, "rule report:"), 1) << snake.output;
  const Result bad = lumiflow_cli("plan " + spec.string() + " --format yaml");
  EXPECT_EQ(bad.status, 2) << bad.output;
}

TEST(Manifest, PathsAreRelativeToTheSpecRootHoweverTheSpecIsNamed) {
  const fs::path d = scratch("paths");
  const std::string spec = "experiments/render/whitted_cornell.json";
  const Result relative =
      shell("cd " + std::string(LUMIFLOW_SOURCE_DIR) + " && " + LUMIFLOW_BINARY + " plan " + spec + " --format json");
  ASSERT_EQ(relative.status, 0) << relative.output;
  // The cheapest case of the experiment, run once with a relative and once with an absolute spec path.
  const std::string label = Json::parse(relative.output)["cases"][0]["label"];
  Result r = shell("cd " + std::string(LUMIFLOW_SOURCE_DIR) + " && " + LUMIFLOW_BINARY + " run " + spec + " --out " +
                   (d / "a").string() + " --case " + label + " --quiet");
  ASSERT_EQ(r.status, 0) << r.output;
  r = lumiflow_cli("run " + (fs::path(LUMIFLOW_SOURCE_DIR) / spec).string() + " --out " + (d / "b").string() + " --case " +
                   label + " --quiet");
  ASSERT_EQ(r.status, 0) << r.output;
  auto manifest = [&](const fs::path& store) {
    for (const auto& c : fs::directory_iterator(store / "whitted_cornell"))
      if (c.path().filename().string().front() != '.') return Json::parse(read_file(c.path() / "manifest.json"));
    return Json();
  };
  const Json a = manifest(d / "a"), b = manifest(d / "b");
  EXPECT_EQ(a["spec_file"], spec);
  EXPECT_EQ(b["spec_file"], spec);
  EXPECT_EQ(a["input_files"], b["input_files"]);
  ASSERT_FALSE(a["input_files"].empty());
  EXPECT_EQ(a["input_files"][0]["path"].get<std::string>().rfind("experiments/scenes/", 0), 0u) << a.dump(2);
}

}  // namespace
