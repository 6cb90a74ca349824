// Shared artifacts: computed once per store, reused by every case and experiment that names
// them, identified by everything that determines them, never left looking complete by a
// killed run, and checked by `lumiflow verify`.
#include "harness/artifact.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <sstream>

#include "harness/atomic_file.h"
#include "harness/runner.h"
#include "harness/sha256.h"
#include "test_solvers.h"

namespace lumiflow::harness {
namespace {

namespace fs = std::filesystem;
using testing::temp_dir;
using testing::write_spec;

Json consumer_spec(const std::string& name, const fs::path& counter, Json sweep_offsets, int power = 2) {
  return Json{{"name", name},
              {"title", "t"},
              {"reproduces", "new"},
              {"solver", "test_consumer"},
              {"params", {{"power", power}, {"counter_file", counter.string()}}},
              {"sweep", {{"offset", std::move(sweep_offsets)}}},
              {"outputs", {{"metrics", {"value", "ref_pixel"}}}}};
}

int lines_of(const fs::path& file) {
  if (!fs::exists(file)) return 0;
  const std::string text = read_file(file);
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

struct Store {
  fs::path dir;
  SolverRegistry registry = testing::test_registry();
  RunOptions options;
  explicit Store(const std::string& name) : dir(temp_dir(name)) {
    options.out_dir = dir / "results";
    options.quiet = true;
  }
  std::vector<LoadedExperiment> load(const std::vector<Json>& specs) {
    std::vector<fs::path> files;
    for (const auto& s : specs) files.push_back(write_spec(dir, s["name"], s));
    return load_experiments(files, "quick", registry);
  }
  RunSummary run(const std::vector<LoadedExperiment>& loaded, std::string* log_text = nullptr) {
    std::ostringstream log;
    const RunSummary s = run_experiments(loaded, registry, options, log);
    if (log_text) *log_text = log.str();
    return s;
  }
};

TEST(Artifacts, ComputedOnceForEveryCaseOfTwoExperimentsAndListedInTheirManifests) {
  Store st("artifact_once");
  const fs::path counter = st.dir / "runs.txt";
  const auto loaded = st.load({consumer_spec("alpha", counter, {0, 1, 2}), consumer_spec("beta", counter, {5, 6})});
  ASSERT_EQ(loaded[0].cases[0].artifacts.size(), 1u);
  const std::string id = loaded[0].cases[0].artifacts.at("reference").id;
  for (const auto& l : loaded)
    for (const auto& c : l.cases) EXPECT_EQ(c.artifacts.at("reference").id, id) << c.label;
  EXPECT_EQ(planned_artifacts(loaded).size(), 1u);

  std::string log;
  const RunSummary s = st.run(loaded, &log);
  EXPECT_EQ(s.computed, 5);
  EXPECT_EQ(s.failed, 0) << (s.failures.empty() ? "" : s.failures[0]);
  EXPECT_EQ(s.artifacts_computed, 1);
  EXPECT_EQ(s.artifacts_reused, 4);
  EXPECT_EQ(lines_of(counter), 1) << "the producer must run once for 5 cases of 2 experiments";
  EXPECT_NE(log.find("artifact _artifacts/" + id + " [test_reference] computed"), std::string::npos) << log;

  const fs::path artifact = artifact_directory(st.options.out_dir, id);
  EXPECT_EQ(case_state(artifact), CaseState::Complete);
  const Json am = Json::parse(read_file(artifact / "manifest.json"));
  EXPECT_EQ(am["artifact_id"], id);
  EXPECT_EQ(am["solver"], "test_reference");
  EXPECT_EQ(am["params"]["power"], 2);
  const double ref_value = read_metrics(artifact)["value"].get<double>();
  for (const auto& l : loaded)
    for (const auto& c : l.cases) {
      const fs::path d = case_directory(st.options, l.experiment, c);
      const Json m = Json::parse(read_file(d / "manifest.json"));
      EXPECT_EQ(m["artifacts"]["reference"]["id"], id);
      EXPECT_EQ(m["artifacts"]["reference"]["dir"], "_artifacts/" + id);
      EXPECT_EQ(read_metrics(d)["value"].get<double>(), ref_value + c.params["offset"].get<double>());
      EXPECT_EQ(read_metrics(d)["ref_pixel"].get<double>(), 2.0);
    }

  // A later run, and a third experiment naming the same artifact, reuse it.
  const auto gamma = st.load({consumer_spec("gamma", counter, {9})});
  EXPECT_EQ(gamma[0].cases[0].artifacts.at("reference").id, id);
  const RunSummary again = st.run(gamma, &log);
  EXPECT_EQ(again.computed, 1);
  EXPECT_EQ(again.artifacts_computed, 0);
  EXPECT_EQ(again.artifacts_reused, 1);
  EXPECT_EQ(lines_of(counter), 1);
  EXPECT_NE(log.find("complete, reused"), std::string::npos) << log;
  // Complete cases are skipped without touching their artifact.
  const RunSummary skipped = st.run(loaded);
  EXPECT_EQ(skipped.skipped, 5);
  EXPECT_EQ(skipped.artifacts_reused + skipped.artifacts_computed, 0);
}

TEST(Artifacts, TwoRunsAtOnceOnOneStoreComputeItOnce) {
  Store st("artifact_parallel");
  const fs::path counter = st.dir / "runs.txt";
  Json spec = consumer_spec("alpha", counter, {0, 1});
  spec["params"]["reference_sleep_ms"] = 300;  // long enough for the second run to meet the first
  const auto loaded = st.load({spec});
  std::vector<pid_t> children;
  for (int i = 0; i < 2; ++i) {
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      const RunSummary s = st.run(loaded);
      _exit(s.failed == 0 ? 0 : 1);
    }
    children.push_back(child);
  }
  for (const pid_t child : children) {
    int status = 0;
    waitpid(child, &status, 0);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  }
  EXPECT_EQ(lines_of(counter), 1) << "the second run must wait for the first one's artifact, not compute its own";
  EXPECT_EQ(case_state(artifact_directory(st.options.out_dir, loaded[0].cases[0].artifacts.at("reference").id)),
            CaseState::Complete);
}

TEST(Artifacts, ForceRecomputesEachArtifactOncePerRun) {
  Store st("artifact_force");
  const fs::path counter = st.dir / "runs.txt";
  const auto loaded = st.load({consumer_spec("alpha", counter, {0, 1, 2})});
  st.run(loaded);
  ASSERT_EQ(lines_of(counter), 1);
  st.options.force = true;
  const RunSummary s = st.run(loaded);
  EXPECT_EQ(s.computed, 3);
  EXPECT_EQ(s.artifacts_computed, 1);
  EXPECT_EQ(lines_of(counter), 2);
}

TEST(Artifacts, IdentityFollowsParametersInputFilesSeedAndProducerVersion) {
  Store st("artifact_identity");
  const fs::path counter = st.dir / "runs.txt";
  auto ids = [&](const Json& spec, const SolverRegistry& registry) {
    const auto l = load_experiments({write_spec(st.dir, spec["name"], spec)}, "quick", registry);
    return std::pair{l[0].cases[0].artifacts.at("reference").id, l[0].cases[0].id};
  };
  const Json base = consumer_spec("alpha", counter, {0});
  const auto [a, case_a] = ids(base, st.registry);
  EXPECT_EQ(ids(base, st.registry).first, a) << "the same request must give the same id";

  Json power = consumer_spec("alpha", counter, {0}, 3);
  const auto [b, case_b] = ids(power, st.registry);
  EXPECT_NE(b, a);
  EXPECT_NE(case_b, case_a) << "a case's id follows the artifacts it uses";

  Json seeded = base;
  seeded["rng_seed"] = 7;
  EXPECT_NE(ids(seeded, st.registry).first, a);
  EXPECT_NE(ids(base, testing::test_registry(2)).first, a) << "the producer's version is part of the id";

  // The content of a file the producer reads, not only its name.
  write_file_atomic(st.dir / "table.csv", "x\n1\n");
  Json with_input = base;
  with_input["params"]["input"] = "table.csv";
  const std::string c1 = ids(with_input, st.registry).first;
  EXPECT_NE(c1, a);
  write_file_atomic(st.dir / "table.csv", "x\n2\n");
  const std::string c2 = ids(with_input, st.registry).first;
  EXPECT_NE(c2, c1);
  write_file_atomic(st.dir / "table.csv", "x\n1\n");
  EXPECT_EQ(ids(with_input, st.registry).first, c1);

  // The artifact records the file it read.
  const auto l = st.load({with_input});
  st.run(l);
  const Json am = Json::parse(read_file(artifact_directory(st.options.out_dir, c1) / "manifest.json"));
  ASSERT_EQ(am["input_files"].size(), 1u);
  EXPECT_EQ(am["input_files"][0]["sha256"], sha256_file(st.dir / "table.csv"));
  EXPECT_EQ(read_metrics(artifact_directory(st.options.out_dir, c1))["input_bytes"].get<double>(), 4.0);
}

TEST(Artifacts, ABadArtifactIsRefusedBeforeAnythingRunsNamingIt) {
  Store st("artifact_bad");
  try {
    st.load({consumer_spec("alpha", st.dir / "runs.txt", {0}, -1)});
    FAIL() << "expected a SpecError";
  } catch (const SpecError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("the artifact 'reference' (test_reference) of case offset=0"), std::string::npos) << m;
    EXPECT_NE(m.find("/power"), std::string::npos) << m;
    EXPECT_NE(m.find("a non-negative power"), std::string::npos) << m;
  }
  EXPECT_FALSE(fs::exists(st.options.out_dir));
}

TEST(Artifacts, AKilledRunLeavesNoArtifactThatLooksCompleteAndTheNextRunCleansUp) {
  Store st("artifact_killed");
  const fs::path gate = st.dir / "gate", started = st.dir / "started";
  write_file_atomic(gate, "closed");
  const Json spec = {{"name", "gated"},
                     {"title", "t"},
                     {"reproduces", "new"},
                     {"solver", "test_consumer"},
                     {"params", {{"gated", true}, {"gate_file", gate.string()}, {"started_file", started.string()}}},
                     {"outputs", {{"metrics", {"value"}}}}};
  const auto loaded = st.load({spec});
  const std::string id = loaded[0].cases[0].artifacts.at("reference").id;
  const fs::path artifact = artifact_directory(st.options.out_dir, id);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {  // the run that gets killed while its artifact is computed
    st.run(loaded);
    _exit(0);
  }
  for (int i = 0; i < 2000 && !fs::exists(started); ++i) usleep(5000);
  ASSERT_TRUE(fs::exists(started)) << "the child never started the artifact";
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  EXPECT_FALSE(fs::exists(artifact)) << "only a staging directory may exist";
  EXPECT_NE(case_state(artifact), CaseState::Complete);
  EXPECT_TRUE(fs::exists(artifact.parent_path() / (".staging-" + id + "-" + std::to_string(child))));
  EXPECT_FALSE(case_is_complete(case_directory(st.options, loaded[0].experiment, loaded[0].cases[0])));

  fs::remove(gate);
  std::string log;
  const RunSummary s = st.run(loaded, &log);
  EXPECT_EQ(s.computed, 1);
  EXPECT_EQ(s.artifacts_computed, 1);
  EXPECT_NE(log.find("cleaned _artifacts/: removed 1 directory left by killed runs"), std::string::npos) << log;
  EXPECT_EQ(case_state(artifact), CaseState::Complete);
  for (const auto& e : fs::directory_iterator(artifact.parent_path()))
    EXPECT_EQ(e.path().filename().string().find(".staging"), std::string::npos) << e.path();
}

TEST(Artifacts, AFailingArtifactFailsEveryCaseThatNeedsItAndIsTriedOnce) {
  Store st("artifact_failing");
  const fs::path counter = st.dir / "runs.txt";
  Json spec = consumer_spec("alpha", counter, {0, 1});
  spec["params"]["fail_reference"] = true;
  const RunSummary s = st.run(st.load({spec}));
  EXPECT_EQ(s.failed, 2);
  ASSERT_EQ(s.failures.size(), 2u);
  for (const auto& f : s.failures) {
    EXPECT_NE(f.find("(test_reference) failed: the reference failed on purpose"), std::string::npos) << f;
  }
  EXPECT_EQ(lines_of(counter), 1) << "a failed artifact is not retried by the next case of the run";
  EXPECT_EQ(s.artifacts_computed, 0);
  for (const auto& e : fs::directory_iterator(st.options.out_dir / kArtifactsDir))
    EXPECT_EQ(e.path().filename().string().rfind(".lock-", 0), 0u) << "only a lock file may remain: " << e.path();
}

// `lumiflow verify` checks the artifacts of a store as it checks cases.
std::pair<int, std::string> lumiflow_cli(const std::string& args) {
  const std::string cmd = std::string(LUMIFLOW_BINARY) + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), pipe)) out += buf.data();
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

TEST(Artifacts, VerifyFindsAnEditedArtifact) {
  Store st("artifact_verify");
  const auto loaded = st.load({consumer_spec("alpha", st.dir / "runs.txt", {0})});
  st.run(loaded);
  const std::string id = loaded[0].cases[0].artifacts.at("reference").id;
  auto [rc, out] = lumiflow_cli("verify --out " + st.options.out_dir.string());
  EXPECT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("cases: 1 complete, 0 tampered, 0 incomplete; artifacts: 1 complete, 0 tampered"),
            std::string::npos)
      << out;
  write_file_atomic(artifact_directory(st.options.out_dir, id) / "metrics.json", "{\"value\": 0.5}\n");
  std::tie(rc, out) = lumiflow_cli("verify --out " + st.options.out_dir.string());
  EXPECT_EQ(rc, 1) << out;
  EXPECT_NE(out.find("TAMPERED   " + artifact_directory(st.options.out_dir, id).string()), std::string::npos) << out;
  // A case that is recomputed then recomputes the edited artifact first.
  st.options.force = true;
  EXPECT_EQ(st.run(loaded).artifacts_computed, 1);
  EXPECT_EQ(case_state(artifact_directory(st.options.out_dir, id)), CaseState::Complete);
}

// The shipped roulette experiment: plan lists its reference before its cases, and the
// artifact line computes it alone.
TEST(Artifacts, PlanListsTheSharedReferenceFirstAndItsLineComputesIt) {
  const fs::path spec = fs::path(LUMIFLOW_SOURCE_DIR) / "experiments" / "render" / "roulette.json";
  const fs::path store = temp_dir("artifact_plan") / "results";
  auto [rc, out] = lumiflow_cli("plan " + spec.string() + " --out " + store.string());
  ASSERT_EQ(rc, 0) << out;
  const auto artifact_at = out.find("--artifact ");
  ASSERT_NE(artifact_at, std::string::npos) << out;
  EXPECT_LT(artifact_at, out.find("--case ")) << out;
  EXPECT_EQ(out.find("--artifact ", artifact_at + 1), std::string::npos) << "one reference for all the cases:\n" << out;
  const std::string id = out.substr(artifact_at + 11, 16);
  std::tie(rc, out) = lumiflow_cli("run " + spec.string() + " --out " + store.string() + " --artifact " + id + " --quiet");
  EXPECT_EQ(rc, 0) << out;
  EXPECT_TRUE(case_is_complete(artifact_directory(store, id))) << out;
  std::tie(rc, out) = lumiflow_cli("run " + spec.string() + " --out " + store.string() + " --case rr=none --quiet");
  EXPECT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("artifact _artifacts/" + id + " [render_image] complete, reused"), std::string::npos) << out;
  std::tie(rc, out) = lumiflow_cli("run " + spec.string() + " --out " + store.string() + " --artifact 0123456789abcdef");
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find("no case of these experiments needs an artifact with id 0123456789abcdef"), std::string::npos) << out;
}

}  // namespace
}  // namespace lumiflow::harness
