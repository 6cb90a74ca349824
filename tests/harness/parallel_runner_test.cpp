// run_experiments_parallel in this process, with test solvers: a case that crashes its worker
// fails alone, the bits and the log of a serial run, a killed run leaves nothing that looks
// complete, the longest cases start first, no worker runs in a fork of a process with threads,
// one worker runs tasks of any thread count with a serial run's bits, each task finds the state
// its worker was forked in, and validating a spec with EXR fields starts no thread.
#include "harness/parallel_runner.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>
#include <sys/stat.h>

#include <cerrno>
#include <cfenv>
#include <cstdlib>
#include <future>
#include <thread>
#include <regex>
#include <sstream>

#include "core/read_file.h"
#include "harness/fields/exr_file.h"
#include "test_solvers.h"

namespace lumiflow::harness {
namespace {

namespace fs = std::filesystem;
using testing::temp_dir;
using testing::write_spec;

// Aborts the process when `crash` is set, as a solver with a broken invariant would.
struct CrashParams {
  int index = 0;
  bool crash = false;
  void read(ParamReader& r) {
    r.get("index", index).get("crash", crash);
    r.finish();
  }
};

void run_crash(const CrashParams& p, CaseContext& ctx) {
  if (p.crash) std::abort();
  ctx.out.metric("index", p.index);
}

// Writes `<started_dir>/<index>` when it starts, then blocks while `gate_file` exists.
struct HoldParams {
  int index = 0;
  std::string gate_file, started_dir;
  void read(ParamReader& r) {
    r.get("index", index).require("gate_file", gate_file).require("started_dir", started_dir);
    r.finish();
  }
};

void run_hold(const HoldParams& p, CaseContext& ctx) {
  write_file_atomic(fs::path(p.started_dir) / std::to_string(p.index), "started");
  while (fs::exists(p.gate_file)) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ctx.out.metric("index", p.index);
}

// Appends its sleep to `order_file` when it starts, then sleeps; its memory estimate falls as
// the sleep grows, so that memory and time order the cases oppositely.
struct SleepParams {
  int sleep_ms = 0;
  std::string order_file;
  void read(ParamReader& r) {
    r.get("sleep_ms", sleep_ms).require("order_file", order_file);
    r.estimate_memory("sleep_ms", 1e6 * (1000 - sleep_ms), "the opposite of the sleep");
    r.finish();
  }
};

void run_sleep(const SleepParams& p, CaseContext& ctx) {
  std::ofstream(p.order_file, std::ios::app) << p.sleep_ms << "\n";
  std::this_thread::sleep_for(std::chrono::milliseconds(p.sleep_ms));
  ctx.out.metric("sleep_ms", p.sleep_ms);
}

// A parallel sum and image in the loops' chunks, whose bits do not depend on the thread count;
// appends "<pid> <threads>" (the process that ran it, the loops' thread count) to `record_file`.
// A case with `threads` runs alone (runs_alone). Its memory estimate, first_mb − 2 × index MB,
// orders the cases.
struct SumParams {
  int index = 0;
  int threads = 0;
  double first_mb = 6;
  std::string record_file;
  void read(ParamReader& r) {
    r.get("index", index).get("threads", threads).get("first_mb", first_mb).require("record_file", record_file);
    r.estimate_memory("index", 1e6 * (first_mb - 2 * index), "the order of the cases");
    r.finish();
  }
};

void run_sum(const SumParams& p, CaseContext& ctx) {
  std::ofstream(p.record_file, std::ios::app) << ::getpid() << " " << max_threads() << "\n";
  const auto value = [&](std::uint64_t stream, std::int64_t i) {
    Rng rng(ctx.rng_seed, {stream, static_cast<std::uint64_t>(i), static_cast<std::uint64_t>(p.index)});
    return rng.uniform();
  };
  ctx.out.metric("sum", deterministic_sum<double>(1 << 16, [&](std::ptrdiff_t i) { return value(0, i); }));
  Image img(64, 64, 1);
  parallel_for(64 * 64, [&](std::ptrdiff_t px) { img.values()[static_cast<std::size_t>(px)] = float(value(1, px)); });
  ctx.out.image("img", std::move(img));
}

// Mode "litter" changes what a task could leave to the next one in its process (the directory,
// the environment, the file mask, the rounding mode); "leak" leaves a file open; every mode then
// measures the state it finds (1 where it is the state the run started in, or littered by
// itself). Each appends its pid to `record_file`. The modes run in this order (their memory
// estimates fall).
constexpr const char* kLitterModes[] = {"litter", "check", "leak", "check_after_leak"};

struct LitterParams {
  std::string mode, record_file, directory;
  int mask = 0;
  void read(ParamReader& r) {
    r.require("mode", mode).require("record_file", record_file).require("directory", directory).get("mask", mask);
    const auto rank = std::find(std::begin(kLitterModes), std::end(kLitterModes), mode) - std::begin(kLitterModes);
    r.estimate_memory("mode", 1e6 * double(10 - rank), "the order of the cases");
    r.finish();
  }
};

void run_litter(const LitterParams& p, CaseContext& ctx) {
  std::ofstream(p.record_file, std::ios::app) << ::getpid() << "\n";
  const bool litter = p.mode == "litter";
  if (litter) {
    fs::current_path("/");
    ::setenv("LUMIFLOW_TEST_LITTER", "1", 1);
    ::umask(077);
    std::fesetround(FE_UPWARD);
  } else if (p.mode == "leak") {
    (void)::open("/dev/null", O_RDONLY);
  }
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ctx.out.metric("same_directory", litter || fs::current_path() == fs::path(p.directory));
  ctx.out.metric("same_environment", litter || std::getenv("LUMIFLOW_TEST_LITTER") == nullptr);
  ctx.out.metric("same_mask", litter || static_cast<int>(mask) == p.mask);
  ctx.out.metric("same_rounding", litter || std::fegetround() == FE_TONEAREST);
}

SolverRegistry registry_with_workers_solvers() {
  SolverRegistry r = testing::test_registry();
  r.add(make_solver<CrashParams>("test_crash", "test", 1, "aborts the process when asked to", run_crash));
  r.add(make_solver<HoldParams>("test_hold", "test", 1, "blocks on a file", run_hold));
  r.add(make_solver<SleepParams>("test_sleep", "test", 1, "sleeps and records its start", run_sleep));
  r.add(make_solver<SumParams>("test_sum", "test", 1, "a parallel sum that records its process and threads", run_sum));
  r.add(make_solver<LitterParams>("test_litter", "test", 1, "changes or checks the process's state", run_litter));
  return r;
}

Json spec_of(const std::string& name, const std::string& solver, const Json& params, const Json& sweep,
             const Json& metrics) {
  return Json{{"name", name},       {"title", "test"}, {"reproduces", "new"},
              {"solver", solver},   {"params", params}, {"sweep", sweep},
              {"outputs", {{"metrics", metrics}}}};
}

struct Fixture {
  fs::path dir;
  SolverRegistry registry = registry_with_workers_solvers();
  std::vector<LoadedExperiment> loaded;
  RunOptions options;
  ParallelRun parallel;

  Fixture(const std::string& name, const std::vector<Json>& specs) : dir(temp_dir(name)) {
    std::vector<fs::path> files;
    for (const Json& s : specs) files.push_back(write_spec(dir, s["name"], s));
    loaded = load_experiments(files, "quick", registry);
    options.out_dir = dir / "results";
    options.quiet = true;
    options.threads = 1;
  }
  RunSummary run_parallel(std::string* log_text = nullptr) {
    std::ostringstream log;
    const RunSummary s = run_experiments_parallel(loaded, registry, options, parallel, log);
    if (log_text) *log_text = log.str();
    return s;
  }
  RunSummary run_serial(std::string* log_text = nullptr) {
    std::ostringstream log;
    const RunSummary s = run_experiments(loaded, registry, options, log);
    if (log_text) *log_text = log.str();
    return s;
  }
  fs::path case_dir(std::size_t experiment, std::size_t i) const {
    return case_directory(options, loaded[experiment].experiment, loaded[experiment].cases[i]);
  }
};

// The log without the times, which differ from run to run, and without the waits for an
// artifact's lock: ArtifactSupply takes the lock of a complete artifact to check it, so two
// workers that start their cases at the same moment may wait for each other.
std::string without_times(const std::string& log) {
  return std::regex_replace(std::regex_replace(log, std::regex(" in [0-9.]+ s"), ""),
                            std::regex("waiting for artifact [^\n]*\n"), "");
}

// A serial run's log in the order of a parallel run's: the shared artifacts first, as they are
// computed first, then the rest.
std::string artifacts_first(const std::string& log) {
  std::string artifacts, rest;
  std::istringstream in(log);
  for (std::string line; std::getline(in, line);) (line.rfind("artifact ", 0) == 0 ? artifacts : rest) += line + "\n";
  return artifacts + rest;
}

// Every result file of a store but the timings and the manifest (times, host), with its SHA-256.
std::map<std::string, std::string> result_bits(const fs::path& store) {
  std::map<std::string, std::string> out;
  for (const auto& experiment : fs::directory_iterator(store))
    for (const auto& c : fs::directory_iterator(experiment.path())) {
      if (!c.is_directory() || c.path().filename().string().front() == '.') continue;
      const Json done = Json::parse(read_file(c.path() / "DONE"));
      for (const auto& [file, sha] : done["sha256"].items())
        if (file != "timings.json" && file != "manifest.json")
          out[fs::relative(c.path() / file, store).string()] = sha.get<std::string>();
    }
  return out;
}

// The entries of a directory whose names start with a dot (locks, staging directories).
std::vector<std::string> hidden_entries(const fs::path& dir) {
  std::vector<std::string> out;
  if (!fs::is_directory(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().front() == '.') out.push_back(e.path().filename().string());
  return out;
}

TEST(ParallelRunner, ACaseThatCrashesItsWorkerFailsAloneAndTheOthersComplete) {
  const rlimit no_core_files = {0, 0};
  ASSERT_EQ(setrlimit(RLIMIT_CORE, &no_core_files), 0);
  Fixture f("crash", {spec_of("crashing", "test_crash", Json::object(),
                              {{"index", {0, 1, 2, 3}}, {"crash", {false, true}}}, {"index"})});
  std::string log;
  const RunSummary s = f.run_parallel(&log);
  EXPECT_EQ(s.computed, 4) << log;
  EXPECT_EQ(s.failed, 4) << log;
  ASSERT_EQ(s.failures.size(), 4u);
  for (const auto& failure : s.failures) {
    EXPECT_NE(failure.find("crash=true"), std::string::npos) << failure;
    EXPECT_NE(failure.find("the worker process was killed by signal " + std::to_string(SIGABRT)), std::string::npos)
        << failure;
  }
  const auto& cases = f.loaded[0].cases;
  for (std::size_t i = 0; i < cases.size(); ++i)
    EXPECT_EQ(case_is_complete(f.case_dir(0, i)), cases[i].params["crash"] == false) << cases[i].label;
  // The next run computes only the crashed cases again, and cleans what they left.
  const RunSummary again = f.run_parallel(&log);
  EXPECT_EQ(again.skipped, 4) << log;
  EXPECT_EQ(again.failed, 4) << log;
  EXPECT_NE(log.find("cleaned crashing/: removed 4 directories left by killed runs"), std::string::npos) << log;
}

TEST(ParallelRunner, TheBitsAndTheLogOfASerialRun) {
  Json mc = testing::mc_spec("mc");
  mc["sweep"] = {{"power", {1, 2, 3, 4, 5}}};
  mc["params"]["image_size"] = 64;  // enough pixels for two threads to share the image loop
  Json reference = {{"name", "consumers"},
                    {"title", "test"},
                    {"reproduces", "new"},
                    {"solver", "test_consumer"},
                    {"params", {{"counter_file", (testing::temp_dir("bits_counter") / "counter").string()}}},
                    {"sweep", {{"offset", {0.0, 1.0, 2.0}}}},
                    {"outputs", {{"metrics", {"value", "ref_pixel"}}}}};
  Fixture f("bits", {mc, reference});
  std::string parallel_log, serial_log;
  // Two threads in each worker: the workers start their own OpenMP teams; this process none.
  f.parallel.threads_per_case = 2;
  f.options.threads = 2;
  const RunSummary p = f.run_parallel(&parallel_log);
  ASSERT_EQ(p.failed, 0) << parallel_log;
  EXPECT_EQ(p.computed, 8);
  EXPECT_EQ(p.artifacts_computed, 1);
  const auto parallel_bits = result_bits(f.options.out_dir);
  fs::rename(f.options.out_dir, f.dir / "parallel");
  f.options.threads = 1;
  const RunSummary s = f.run_serial(&serial_log);
  ASSERT_EQ(s.failed, 0) << serial_log;
  EXPECT_EQ(without_times(parallel_log), without_times(artifacts_first(serial_log)));
  int metrics_files = 0;
  for (const auto& [file, sha] : parallel_bits) metrics_files += file.ends_with("metrics.json");
  EXPECT_EQ(metrics_files, 5 + 3 + 1) << "the mc cases, the consumers and their artifact";
  EXPECT_EQ(parallel_bits, result_bits(f.options.out_dir));

  // --force recomputes the shared artifact once, as a serial run does, and logs it the same way.
  f.options.force = true;
  f.run_serial(&serial_log);
  f.options.out_dir = f.dir / "parallel";
  f.run_parallel(&parallel_log);
  EXPECT_EQ(without_times(parallel_log), without_times(artifacts_first(serial_log)));
  EXPECT_NE(without_times(parallel_log).find("] computed for consumers/offset=0.0\n"), std::string::npos) << parallel_log;
}

TEST(ParallelRunner, AKilledRunLeavesNothingThatLooksComplete) {
  const fs::path dir = temp_dir("killed_parallel");
  const fs::path gate = dir / "gate", started = dir / "started";
  fs::create_directories(started);
  write_file_atomic(gate, "closed");
  Fixture f("killed", {spec_of("held", "test_hold", {{"gate_file", gate.string()}, {"started_dir", started.string()}},
                               {{"index", {0, 1, 2}}}, {"index"})});
  // This process adopts the workers of the run it kills, so that it can wait until they are gone.
  ASSERT_EQ(prctl(PR_SET_CHILD_SUBREAPER, 1), 0);
  const pid_t run = fork();
  ASSERT_GE(run, 0);
  if (run == 0) {  // the run that gets killed with its workers, as Ctrl-C kills a terminal's job
    setpgid(0, 0);
    f.run_parallel();
    _exit(0);
  }
  setpgid(run, run);
  for (int i = 0; i < 2000 && !(fs::exists(started / "0") && fs::exists(started / "1")); ++i) usleep(5000);
  ASSERT_TRUE(fs::exists(started / "0") && fs::exists(started / "1")) << "two workers never started their cases";
  EXPECT_FALSE(fs::exists(started / "2")) << "a third case started beside two";
  ASSERT_EQ(kill(-run, SIGKILL), 0);
  while (waitpid(-1, nullptr, 0) > 0 || errno == EINTR) {
  }
  for (std::size_t i = 0; i < 3; ++i) EXPECT_FALSE(fs::exists(f.case_dir(0, i))) << "only staging directories may exist";
  EXPECT_FALSE(hidden_entries(f.case_dir(0, 0).parent_path()).empty()) << "the killed workers' staging directories";

  // The next run breaks the dead workers' locks, cleans their directories and computes every case.
  fs::remove(gate);
  std::string log;
  const RunSummary s = f.run_parallel(&log);
  EXPECT_EQ(s.computed, 3) << log;
  EXPECT_NE(log.find("cleaned held/: removed 2 directories left by killed runs"), std::string::npos) << log;
  for (std::size_t i = 0; i < 3; ++i) EXPECT_TRUE(case_is_complete(f.case_dir(0, i)));
  EXPECT_EQ(hidden_entries(f.case_dir(0, 0).parent_path()), std::vector<std::string>{}) << log;
}

// The sleeps of the cases in the order they started.
std::vector<int> start_order(const fs::path& order_file) {
  std::vector<int> out;
  std::istringstream in(read_file(order_file));
  for (int ms; in >> ms;) out.push_back(ms);
  fs::remove(order_file);
  return out;
}

TEST(ParallelRunner, TheLongestCasesStartFirst) {
  const fs::path order = temp_dir("order") / "order";
  Fixture f("longest", {spec_of("sleeps", "test_sleep", {{"order_file", order.string()}},
                                {{"sleep_ms", {20, 300, 150, 0}}}, {"sleep_ms"})});
  f.parallel.jobs = 1;  // one at a time: the start order is the priority order
  // A store without earlier runs: the largest memory estimate first.
  ASSERT_EQ(f.run_parallel().computed, 4);
  EXPECT_EQ(start_order(order), (std::vector<int>{0, 20, 150, 300}));
  // Then the longest earlier run first.
  f.options.force = true;
  ASSERT_EQ(f.run_parallel().computed, 4);
  EXPECT_EQ(start_order(order), (std::vector<int>{300, 150, 20, 0}));
  // A case that never ran (a new sleep: it may be the longest) before those with an estimate.
  const Json spec = spec_of("sleeps", "test_sleep", {{"order_file", order.string()}},
                            {{"sleep_ms", {20, 300, 150, 0, 50}}}, {"sleep_ms"});
  f.loaded = load_experiments({write_spec(f.dir, "sleeps", spec)}, "quick", f.registry);
  ASSERT_EQ(f.run_parallel().computed, 5);
  EXPECT_EQ(start_order(order), (std::vector<int>{50, 300, 150, 20, 0}));
}

TEST(ParallelRunner, AProcessWithThreadsForksNoWorkerThatWouldRunInIt) {
  Fixture f("threads", {testing::mc_spec("mc")});
  // Another thread, as a library's pool would have: a forked worker would not get it.
  std::promise<void> release;
  std::thread other([done = release.get_future()]() mutable { done.wait(); });
  try {
    f.run_parallel();  // no program to start the workers anew with
    ADD_FAILURE() << "expected the run to refuse to fork its workers";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("this process runs 2 threads, so a forked worker would get only the calling one"),
              std::string::npos)
        << e.what();
  }
  release.set_value();
  other.join();
  EXPECT_TRUE(!fs::exists(f.options.out_dir) || result_bits(f.options.out_dir).empty()) << "nothing ran";
}

// Lines of a file, each split into its numbers.
std::vector<std::vector<long>> records(const fs::path& file) {
  std::vector<std::vector<long>> out;
  std::istringstream in(read_file(file));
  for (std::string line; std::getline(in, line);) {
    std::istringstream fields(line);
    out.emplace_back();
    for (long v; fields >> v;) out.back().push_back(v);
  }
  return out;
}

TEST(ParallelRunner, OneWorkerRunsTasksOfEveryThreadCountWithTheBitsOfASerialRun) {
  const fs::path record = temp_dir("one_worker_record") / "record";
  // Ordinary cases (2 threads) and cases that set their own threads (they run alone, 1 thread),
  // alternating in the order of their memory estimates: 6, 5, 4, 3, 2, 1 MB.
  Json wide = spec_of("wide", "test_sum", {{"record_file", record.string()}, {"first_mb", 6.0}}, {{"index", {0, 1, 2}}},
                      {"sum"});
  Json narrow = spec_of("narrow", "test_sum", {{"record_file", record.string()}, {"first_mb", 5.0}, {"threads", 1}},
                        {{"index", {0, 1, 2}}}, {"sum"});
  wide["outputs"]["images"] = narrow["outputs"]["images"] = {"img"};
  Fixture f("one_worker", {wide, narrow});
  f.parallel.jobs = 1;
  f.parallel.threads_per_case = 2;
  f.parallel.exclusive_threads = 1;
  std::string parallel_log, serial_log;
  const RunSummary p = f.run_parallel(&parallel_log);
  ASSERT_EQ(p.computed, 6) << parallel_log;
  const auto ran = records(record);
  ASSERT_EQ(ran.size(), 6u);
  std::vector<long> threads;
  for (const auto& r : ran) {
    ASSERT_EQ(r.size(), 2u);
    EXPECT_EQ(r[0], ran[0][0]) << "every task in one worker";
    threads.push_back(r[1]);
  }
  EXPECT_NE(ran[0][0], static_cast<long>(::getpid())) << "in a worker, not in this process";
  EXPECT_EQ(threads, (std::vector<long>{2, 1, 2, 1, 2, 1}));
  const auto parallel_bits = result_bits(f.options.out_dir);
  fs::rename(f.options.out_dir, f.dir / "parallel");
  const RunSummary s = f.run_serial(&serial_log);
  ASSERT_EQ(s.failed, 0) << serial_log;
  EXPECT_EQ(without_times(parallel_log), without_times(serial_log));
  EXPECT_EQ(parallel_bits.size(), 6u * 3u) << "metrics, PNG and PFM of each case";
  EXPECT_EQ(parallel_bits, result_bits(f.options.out_dir));
}

TEST(ParallelRunner, EachTaskStartsFromTheStateItsWorkerWasForkedIn) {
  const fs::path record = temp_dir("state_record") / "record";
  const mode_t mask = ::umask(0);
  ::umask(mask);
  Json modes = Json::array();
  for (const char* m : kLitterModes) modes.push_back(m);
  Json spec = spec_of("state", "test_litter",
                      {{"record_file", record.string()}, {"directory", fs::current_path().string()}, {"mask", int(mask)}},
                      {{"mode", modes}}, {"same_directory", "same_environment", "same_mask", "same_rounding"});
  Fixture f("state", {spec});
  f.parallel.jobs = 1;
  std::string log;
  const RunSummary s = f.run_parallel(&log);
  ASSERT_EQ(s.computed, 4) << log;
  for (std::size_t i = 0; i < 4; ++i) {
    const Json metrics = read_metrics(f.case_dir(0, i));
    EXPECT_EQ(metrics.size(), 4u);
    for (const auto& [name, value] : metrics.items()) EXPECT_EQ(value.get<double>(), 1.0) << f.loaded[0].cases[i].label << " " << name;
  }
  const auto pids = records(record);
  ASSERT_EQ(pids.size(), 4u);
  EXPECT_EQ(pids[1], pids[0]) << "the task after the one that littered ran in the same worker";
  EXPECT_EQ(pids[2], pids[0]);
  EXPECT_NE(pids[3], pids[2]) << "a worker that a task left with a file open is replaced";
  EXPECT_EQ(hidden_entries(f.case_dir(0, 0).parent_path()), std::vector<std::string>{}) << log;
}

// Validating a spec that asks for EXR fields asks the field codecs plugin what it offers; the
// plugin, whose libraries start threads, is loaded by a child then, and by the workers that
// write the files, so that this process keeps one thread and forks its workers.
TEST(ParallelRunner, ValidatingAnExrSpecStartsNoThreadAndTheWorkersWriteTheFiles) {
  if (!exr_available()) GTEST_SKIP() << "built without OpenEXR";
  Json spec = testing::mc_spec("exr");
  spec["outputs"]["fields"] = {"exr"};
  Fixture f("exr", {spec});
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line) && line.rfind("Threads:", 0) != 0) {
  }
  EXPECT_EQ(line.substr(line.find_first_not_of(" \t", 8)), "1") << "the plugin was loaded into this process";
  std::string parallel_log, serial_log;
  const RunSummary p = f.run_parallel(&parallel_log);  // no program: only forked workers can run
  ASSERT_EQ(p.computed, 2) << parallel_log;
  const auto parallel_bits = result_bits(f.options.out_dir);
  EXPECT_EQ(std::count_if(parallel_bits.begin(), parallel_bits.end(), [](const auto& file) { return file.first.ends_with(".exr"); }), 2);
  fs::rename(f.options.out_dir, f.dir / "parallel");
  ASSERT_EQ(f.run_serial(&serial_log).computed, 2) << serial_log;
  EXPECT_EQ(parallel_bits, result_bits(f.options.out_dir));
}

}  // namespace
}  // namespace lumiflow::harness
