// lumiflow: runs declarative experiments, checks goldens, plans cluster runs.
//
//   lumiflow run SPEC... [--scale quick|full] [--out DIR] [--jobs N] [--threads N] [--force] [--case LABEL]
//   lumiflow validate SPEC... [--scale quick|full]
//   lumiflow verify [--out DIR]
//   lumiflow list [--solvers [--params [--markdown]]]
//   lumiflow golden check|update [SPEC...] [--force]
//   lumiflow plan SPEC... [--scale quick|full] [--out DIR] [--format text|json|snakemake|slurm]
//
// Exit status: 0 success, 1 a case or golden check failed, 2 bad input (spec or usage).
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "app/param_listing.h"
#include "app/register_solvers.h"
#include "core/read_file.h"
#include "core/thread_pool.h"
#include "harness/artifact.h"
#include "harness/build_info.h"
#include "harness/free_cores.h"
#include "harness/golden.h"
#include "harness/parallel_runner.h"
#include "harness/plan_format.h"
#include "harness/runner.h"

namespace fs = std::filesystem;
using namespace lumiflow;
using namespace lumiflow::harness;

namespace {

fs::path default_experiments_dir() {
  if (fs::is_directory("experiments")) return "experiments";
  return fs::path(LUMIFLOW_SOURCE_DIR) / "experiments";
}

// Spec files of the shipped experiments: experiments/<family>/<name>.json.
std::vector<fs::path> shipped_specs(const fs::path& root) {
  std::vector<fs::path> out;
  if (!fs::is_directory(root)) return out;
  for (const auto& family : fs::directory_iterator(root)) {
    const std::string name = family.path().filename().string();
    if (!family.is_directory() || name == "schema" || name == "scenes") continue;
    for (const auto& f : fs::directory_iterator(family.path()))
      if (f.is_regular_file() && f.path().extension() == ".json") out.push_back(f.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Each argument is a spec file or a directory of them; a directory without any is an error,
// so that a mistyped path never "succeeds" by running nothing.
std::vector<fs::path> expand_spec_args(const std::vector<std::string>& args) {
  std::vector<fs::path> out;
  for (const auto& a : args) {
    if (fs::is_directory(a)) {
      auto more = shipped_specs(a);
      if (more.empty())
        for (const auto& f : fs::directory_iterator(a))
          if (f.path().extension() == ".json") more.push_back(f.path());
      if (more.empty())
        throw SpecError(a, "", "expected a spec file or a directory with spec files (<family>/<name>.json), "
                               "but the directory has none");
      std::sort(more.begin(), more.end());
      out.insert(out.end(), more.begin(), more.end());
    } else {
      if (const std::string problem = regular_file_problem(a); !problem.empty())
        throw SpecError(a, "", "expected a spec file, but it " + problem);
      out.emplace_back(a);
    }
  }
  return out;
}

// The number of threads a case may ask for: far beyond the cores only slows a run down, and
// the thread pool runs at most 256 threads (core/thread_pool.h).
constexpr int kMaxThreads = 256;

std::string version_string() {
  const BuildInfo& b = build_info();
  return fmt::format("lumiflow {} (commit {}{}, {} build, {})", b.version, b.git_commit.substr(0, 12),
                     b.git_dirty ? ", dirty" : "", b.build_type, b.compiler);
}

int cmd_golden(const std::string& action, const std::vector<std::string>& spec_args, RunOptions options,
               const fs::path& golden_root, const SolverRegistry& registry, const fs::path& experiments_dir) {
  const auto specs = spec_args.empty() ? shipped_specs(experiments_dir) : expand_spec_args(spec_args);
  options.scale = "quick";  // goldens are defined at the quick scale
  const auto loaded = load_experiments(specs, options.scale, registry, options.limits);
  // Only the cases that the goldens cover are run.
  std::vector<LoadedExperiment> covered;
  for (const auto& l : loaded) {
    LoadedExperiment c{l.experiment, {}};
    for (const auto& cs : l.cases)
      if (golden_covers(l.experiment, cs)) c.cases.push_back(cs);
    covered.push_back(std::move(c));
  }
  const RunSummary run = run_experiments(covered, registry, options, std::cerr);
  int failures = run.failed;
  int checked = 0, updated = 0;
  for (const auto& l : covered) {
    const Experiment& e = l.experiment;
    if (!e.golden.contains("metrics") && !e.golden.contains("images")) {
      std::cout << fmt::format("FAIL {}: declares no golden checks (add a \"golden\" section)\n", e.name);
      ++failures;
      continue;
    }
    for (const auto& c : l.cases) {
      const fs::path dir = case_directory(options, e, c);
      if (!case_is_complete(dir)) continue;  // its failure is already counted
      GoldenReport report;
      try {
        report = check_golden(e, c, dir, golden_root);
      } catch (const std::exception& err) {
        // One unreadable record or result fails its case; the other cases are still checked.
        std::cout << fmt::format("FAIL {}/{}: {}\n", e.name, c.label, err.what());
        ++failures;
        ++checked;
        continue;
      }
      ++checked;
      if (action == "update") {
        if (report.pass()) continue;
        std::cout << update_golden(e, c, dir, golden_root, report);
        ++updated;
        continue;
      }
      if (report.golden_missing) {
        std::cout << fmt::format("FAIL {}/{}: golden missing ({}); `lumiflow golden update {}` writes it\n", e.name,
                                 c.label, report.golden_file.string(), e.file.string());
        ++failures;
        continue;
      }
      std::cout << fmt::format("{} {}/{}\n", report.pass() ? "ok  " : "FAIL", e.name, c.label);
      for (const auto& check : report.checks)
        if (!check.pass || !report.pass()) std::cout << fmt::format("    {} {}: {}\n", check.pass ? "ok  " : "FAIL", check.what, check.detail);
      failures += !report.pass();
    }
  }
  if (action == "update") std::cout << fmt::format("{} golden record(s) rewritten, {} unchanged\n", updated, checked - updated);
  else std::cout << fmt::format("{} case(s) checked, {} failure(s)\n", checked, failures);
  return failures ? 1 : 0;
}

// The thread count of a run whose `jobs` cases run at once. --threads 0: the cores that no
// other process keeps busy (see harness/free_cores.h). An explicit count is used as given, with
// a note when its threads (over all the cases at once) outnumber those cores: a loop does not
// wait for a thread that has not started on it (solvers/core/thread_pool.h), and its waiting
// threads then sleep instead of spinning, since a spinning thread takes the core from the one
// it waits for when two share it. Returns the count to use.
int thread_count(int requested, int jobs, const CoreUse& use) {
  if (requested == 0) {
    if (use.busy > 0)
      std::cerr << fmt::format("note: {} of {} cores are busy with other processes; running on {} thread(s) "
                               "(--threads N overrides)\n",
                               use.busy, use.allowed, use.free());
    return use.free();
  }
  if (requested > 1 && requested * jobs > use.free()) {
    const std::string asked = jobs > 1 ? fmt::format("{} cases at once with {} thread(s) each", jobs, requested)
                                       : fmt::format("{} thread(s)", requested);
    std::cerr << fmt::format("note: {} asked for, but only {} of {} cores are free: waiting threads sleep "
                             "instead of spinning\n",
                             asked, use.free(), use.allowed);
    ThreadPool::set_passive(true);
  }
  return requested;
}

// Every case directory of a run store: complete (its files match DONE), tampered, or
// incomplete. Exit 1 when any is tampered.
int cmd_verify(const fs::path& store) {
  if (!fs::is_directory(store)) throw SpecError(store, "", "expected a run store directory, but it does not exist");
  // Cases and shared artifacts (<store>/_artifacts/<id>) are counted apart.
  struct Counts {
    int complete = 0, tampered = 0, incomplete = 0;
  } cases, artifacts;
  std::vector<fs::path> dirs;
  for (const auto& experiment : fs::directory_iterator(store)) {
    if (!experiment.is_directory()) continue;
    for (const auto& c : fs::directory_iterator(experiment.path()))
      if (c.is_directory() && c.path().filename().string().front() != '.') dirs.push_back(c.path());
  }
  std::sort(dirs.begin(), dirs.end());
  for (const auto& d : dirs) {
    Counts& n = d.parent_path().filename() == kArtifactsDir ? artifacts : cases;
    switch (case_state(d)) {
      case CaseState::Complete: ++n.complete; break;
      case CaseState::Tampered:
        ++n.tampered;
        std::cout << "TAMPERED   " << d.string() << " (a file differs from its SHA-256 in DONE)\n";
        break;
      case CaseState::Incomplete:
        ++n.incomplete;
        std::cout << "incomplete " << d.string() << "\n";
        break;
    }
  }
  std::cout << fmt::format("cases: {} complete, {} tampered, {} incomplete; artifacts: {} complete, {} tampered, {} "
                           "incomplete\n",
                           cases.complete, cases.tampered, cases.incomplete, artifacts.complete, artifacts.tampered,
                           artifacts.incomplete);
  return cases.tampered + artifacts.tampered ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"lumiflow: reproducible experiments and test oracles for graphics algorithms"};
  app.set_version_flag("--version", version_string());
  app.require_subcommand(1);

  RunOptions options;
  std::vector<std::string> specs;
  std::string only_case;
  fs::path golden_root = "golden";
  fs::path experiments_dir = default_experiments_dir();
  bool list_solvers = false;
  std::string golden_action;

  double max_memory_gb = 0;  // 0: the default limit
  const std::string default_memory = format_bytes(default_max_memory_bytes());
  auto add_memory_option = [&](CLI::App* sub) {
    sub->add_option("--max-memory", max_memory_gb,
                    "refuse cases whose estimated memory exceeds this many GB (default: 80 % of physical memory, " +
                        default_memory + ")")
        ->check(CLI::PositiveNumber);
  };
  auto add_run_options = [&](CLI::App* sub, bool with_scale) {
    if (with_scale) sub->add_option("--scale", options.scale, "quick (tests, main job) or full")->check(CLI::IsMember({"quick", "full"}));
    sub->add_option("--out", options.out_dir, "run store directory")->capture_default_str();
    sub->add_option("--threads", options.threads, "worker threads (0: the cores no other process keeps busy)")
        ->check(CLI::Range(0, kMaxThreads).description("0 (the cores no other process keeps busy) to " +
                                                   std::to_string(kMaxThreads)));
    sub->add_flag("--quiet", options.quiet, "no progress on stderr");
    add_memory_option(sub);
  };

  auto* run = app.add_subcommand("run", "run experiments (each case is skipped when already complete)");
  run->add_option("specs", specs, "experiment spec files or directories")->required();
  add_run_options(run, true);
  run->add_flag("--force", options.force, "recompute complete cases");
  run->add_option("--case", only_case, "run only the case with this label");
  run->add_option("--artifact", options.only_artifact, "compute only the shared artifact with this id (see `plan`)");
  int jobs = 0;
  run->add_option("--jobs,-j", jobs,
                  "cases at once, each in a worker process with max(1, free cores / N) threads (default: the cores "
                  "no other process keeps busy)");
  std::string when_locked = "wait";
  run->add_option("--if-locked", when_locked,
                  "when another process computes a case: wait for it (then skip the case it completed) or skip it")
      ->check(CLI::IsMember({"wait", "skip"}))
      ->capture_default_str();
  int stale_lock_seconds = static_cast<int>(options.lock.stale_after.count());
  run->add_option("--stale-lock", stale_lock_seconds,
                  "seconds without a heartbeat after which another host's lock is stale (a lock of this host is "
                  "stale as soon as its process is gone)")
      ->check(CLI::Range(10, 7 * 24 * 3600))
      ->capture_default_str();
  run->add_flag("--worker", options.worker, "")->group("");  // a worker of `run --jobs`, started anew

  auto* validate = app.add_subcommand(
      "validate", "check spec files, every case's parameters, scenes and memory estimates at both scales; run nothing");
  validate->add_option("specs", specs, "experiment spec files or directories")->required();
  std::string validate_scale;
  validate->add_option("--scale", validate_scale, "only this scale (default: quick and full)")
      ->check(CLI::IsMember({"quick", "full"}));
  add_memory_option(validate);

  auto* verify = app.add_subcommand("verify", "check every case of a run store against the SHA-256 of its files");
  verify->add_option("--out", options.out_dir, "run store directory")->capture_default_str();

  auto* list = app.add_subcommand("list", "the shipped experiments and what each reproduces");
  list->add_flag("--solvers", list_solvers, "list the registered solvers instead");
  bool list_params = false, list_markdown = false;
  list->add_flag("--params", list_params, "with --solvers: each solver's parameters (type, default, unit, bounds)");
  list->add_flag("--markdown", list_markdown, "with --params: as the Markdown of docs/parameters.md");
  list->add_option("--experiments", experiments_dir, "experiments directory");

  auto* golden = app.add_subcommand("golden", "compare quick-scale results with golden/, or rewrite failing goldens");
  golden->add_option("action", golden_action, "check or update")->required()->check(CLI::IsMember({"check", "update"}));
  golden->add_option("specs", specs, "spec files or directories (default: all shipped)");
  golden->add_option("--golden-dir", golden_root, "golden records directory")->capture_default_str();
  golden->add_option("--experiments", experiments_dir, "experiments directory");
  add_run_options(golden, false);
  golden->add_flag("--force", options.force, "recompute the cases even when complete (tests use it: a code change "
                                              "that keeps the case ids must not be checked on stale results)");

  auto* plan = app.add_subcommand(
      "plan", "the jobs of a sweep for another engine: shell commands, JSON, a Snakefile or a Slurm script");
  plan->add_option("specs", specs, "experiment spec files or directories")->required();
  plan->add_option("--scale", options.scale, "quick or full")->check(CLI::IsMember({"quick", "full"}));
  plan->add_option("--out", options.out_dir, "run store directory")->capture_default_str();
  std::string plan_format = "text";
  plan->add_option("--format", plan_format,
                   "text (one shell command per job), json (workflow/Snakefile reads it), snakemake (a Snakefile) or "
                   "slurm (a script that submits job arrays)")
      ->check(CLI::IsMember(plan_format_names()))
      ->capture_default_str();
  int plan_threads = 1;
  plan->add_option("--threads", plan_threads, "threads of every job")->check(CLI::Range(1, kMaxThreads))->capture_default_str();
  fs::path report_out = "report/out";
  plan->add_option("--report-out", report_out, "where the report job writes the report")->capture_default_str();
  bool no_report = false;
  plan->add_flag("--no-report", no_report, "no report job");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }

  try {
    if (options.out_dir.empty()) {
      std::cerr << "error: --out: expected a run store directory, got an empty path\n";
      return 2;
    }
    if (max_memory_gb > 0) options.limits.max_memory_bytes = max_memory_gb * 1e9;
    if (run->parsed() && run->count("--jobs") > 0 && jobs < 1) {
      std::cerr << fmt::format("error: --jobs: expected the number of cases to run at once, at least 1, got {}\n", jobs);
      return 2;
    }
    options.lock.when_locked = when_locked == "skip" ? WhenLocked::Skip : WhenLocked::Wait;
    options.lock.stale_after = std::chrono::seconds(stale_lock_seconds);
    // Several cases at once unless one case or artifact is asked for: by default one per
    // free core (so one at a time while other processes keep the cores busy: measured on a
    // loaded 2-core machine, a second worker only added its start-up time), each with
    // max(1, free cores / jobs) threads.
    // A worker's threads were chosen by its parent.
    // The loops' pool learns the free cores too: a loop of more threads than that (a spec's own
    // `threads`, say) waits passively (solvers/core/thread_pool.h).
    CoreUse use;
    const bool sampled = (run->parsed() || golden->parsed()) && !options.worker;
    bool parallel_run = false;
    if (sampled) {
      use = sample_core_use();
      ThreadPool::set_free_cores(use.free());
      if (run->parsed() && run->count("--jobs") == 0) jobs = use.free();
      if (!run->parsed()) options.threads = thread_count(options.threads, 1, use);
    }
    const SolverRegistry registry = make_registry();
    if (run->parsed()) {
      const auto loaded = load_experiments(expand_spec_args(specs), options.scale, registry, options.limits);
      if (!only_case.empty()) {
        bool found = false;
        for (const auto& l : loaded)
          for (const auto& c : l.cases) found |= c.label == only_case;
        if (!found) {
          std::cerr << "error: no case labelled '" << only_case << "' (see `lumiflow plan`)\n";
          return 2;
        }
      }
      if (sampled) {
        // No more jobs than cases: the others would only count against the threads' cores.
        std::size_t cases = 0;
        for (const auto& l : loaded) cases += l.cases.size();
        jobs = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(jobs), std::max<std::size_t>(cases, 1)));
        parallel_run = jobs > 1 && only_case.empty() && options.only_artifact.empty();
        options.threads = thread_count(options.threads, parallel_run ? jobs : 1, use);
      }
      const bool threads_given = run->count("--threads") > 0;
      RunSummary s;
      if (parallel_run) {
        ParallelRun parallel;
        parallel.jobs = jobs;
        parallel.threads_per_case = threads_given ? options.threads : std::max(1, use.free() / jobs);
        parallel.exclusive_threads = threads_given ? options.threads : use.free();
        parallel.program = fs::canonical("/proc/self/exe").string();
        parallel.worker_args = {"--scale", options.scale, "--out", options.out_dir.string(), "--if-locked", when_locked,
                                "--stale-lock", std::to_string(stale_lock_seconds)};
        if (max_memory_gb > 0) parallel.worker_args.insert(parallel.worker_args.end(), {"--max-memory", fmt::format("{}", max_memory_gb)});
        if (options.force) parallel.worker_args.push_back("--force");
        s = run_experiments_parallel(loaded, registry, options, parallel, std::cout);
      } else {
        // An artifact's own worker computes it (under --force too), as a serial run does; a
        // case's worker takes the artifacts its parent computed first.
        RunOptions here = options;
        here.worker = options.worker && options.only_artifact.empty();
        s = run_experiments(loaded, registry, here, std::cout, only_case);
      }
      // A worker's case line says it all (an artifact's worker says why it failed); its parent
      // sums up.
      if (options.worker) {
        if (!options.only_artifact.empty())
          for (const auto& f : s.failures) std::cerr << "error: " << f << "\n";
        return s.failed ? 1 : 0;
      }
      std::cout << fmt::format("{} computed, {} skipped (complete), {} failed\n", s.computed, s.skipped, s.failed);
      for (const auto& f : s.failures) std::cerr << "error: " << f << "\n";
      return s.failed ? 1 : 0;
    }
    if (validate->parsed()) {
      const auto files = expand_spec_args(specs);
      const std::vector<std::string> scales =
          validate_scale.empty() ? std::vector<std::string>{"quick", "full"} : std::vector<std::string>{validate_scale};
      for (const auto& scale : scales) {
        const auto loaded = load_experiments(files, scale, registry, options.limits);
        for (const auto& l : loaded)
          std::cout << fmt::format("ok {} ({} case(s) at the {} scale)\n", l.experiment.file.string(), l.cases.size(), scale);
      }
      return 0;
    }
    if (verify->parsed()) return cmd_verify(options.out_dir);
    if (list->parsed()) {
      if ((list_params || list_markdown) && !list_solvers) {
        std::cerr << "error: --params and --markdown go with --solvers\n";
        return 2;
      }
      if (list_markdown && !list_params) {
        std::cerr << "error: --markdown goes with --params\n";
        return 2;
      }
      if (list_params) return write_param_docs(registry.all(), list_markdown, std::cout, std::cerr) == 0 ? 0 : 1;
      if (list_solvers) {
        for (const auto* s : registry.all())
          std::cout << fmt::format("{:<24} {:<7} v{:<3} {}\n", s->name, s->family, s->version, s->summary);
        return 0;
      }
      for (const auto& f : shipped_specs(experiments_dir)) {
        const Experiment e = load_experiment(f);
        std::cout << fmt::format("{:<44} {}\n{:<44} reproduces: {}\n", f.lexically_normal().string(), e.title, "",
                                 e.reproduces);
      }
      return 0;
    }
    if (golden->parsed()) return cmd_golden(golden_action, specs, options, golden_root, registry, experiments_dir);
    if (plan->parsed()) {
      const auto loaded = load_experiments(expand_spec_args(specs), options.scale, registry, options.limits);
      PlanRequest request;
      request.program = fs::canonical("/proc/self/exe");
      request.threads = plan_threads;
      if (!no_report) {
        request.report_script = fs::path(LUMIFLOW_SOURCE_DIR) / "report" / "make_report.py";
        request.report_out = report_out;
      }
      write_plan(plan_format, make_plan(loaded, registry, options, request), std::cout);
      return 0;
    }
  } catch (const SpecError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
