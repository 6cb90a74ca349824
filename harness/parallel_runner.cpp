#include "harness/parallel_runner.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <optional>
#include <set>
#include <sstream>

#include "harness/cost_estimate.h"

namespace lumiflow::harness {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

bool runs_alone(const Experiment& e, const Case& c, const std::string& scale) {
  return e.repeat_for(scale) > 1 || c.params.contains("threads");
}

namespace {

enum class TaskState { Pending, Running, Done };

// One worker process to run: a shared artifact or a case.
struct Task {
  const LoadedExperiment* experiment = nullptr;
  const Case* c = nullptr;           // null for an artifact
  const Artifact* artifact = nullptr;
  std::string name;                  // "experiment/label" or "_artifacts/<id>"
  std::string needed_by;             // an artifact's first case to compute, "experiment/label"
  std::vector<std::size_t> needs;    // the artifact tasks it waits for
  std::optional<double> seconds;     // expected wall time, from earlier runs
  double memory_bytes = 0;
  bool alone = false;
  int threads = 1;

  TaskState state = TaskState::Pending;
  pid_t pid = -1;
  int fd = -1;
  std::string output;  // the worker's stdout and stderr
  Clock::time_point started;
  double took = 0;
  CaseStatus status = CaseStatus::Failed;
  std::string message;  // why it failed
};

// Whether to run `a` before `b`: artifacts first (cases wait for them), then the longest
// first: a task never run (no estimate) before one with an estimate, those by memory.
bool runs_before(const Task& a, const Task& b) {
  if ((a.c == nullptr) != (b.c == nullptr)) return a.c == nullptr;
  if (a.seconds.has_value() != b.seconds.has_value()) return !a.seconds.has_value();
  if (a.seconds && *a.seconds != *b.seconds) return *a.seconds > *b.seconds;
  return a.memory_bytes > b.memory_bytes;
}

// The threads of this process (/proc/self/status), 0 when it cannot tell.
int threads_of_this_process() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("Threads:", 0) == 0) return std::atoi(line.c_str() + 8);
  return 0;
}

// The task, in the forked worker: what a serial run does for it (runner.cpp), and only that:
// the parent has already checked the store and cleaned what killed runs left (a worker that
// cleaned again would remove the directories of siblings that crashed, and log it within its
// own case). Its log line (a failed artifact's, as "error: ...") goes to stdout, for the
// parent to read. Returns the worker's exit status.
int run_task_in_worker(const Task& t, const SolverRegistry& registry, const RunOptions& run_options) {
  RunOptions options = run_options;
  options.quiet = true;
  options.threads = t.threads;
  // The artifacts a case needs are complete (their tasks ran first); an artifact's own worker
  // computes it, under --force too, as a serial run does.
  options.worker = t.c != nullptr;
  Progress progress(false);
  ArtifactSupply artifacts(registry, options, std::cout, progress);
  const Experiment& e = t.experiment->experiment;
  try {
    if (!t.c) {
      artifacts.provide(e, *t.artifact, t.needed_by, 0, 1);
      return 0;
    }
    const CaseResult r = run_case(e, *t.c, registry, options, progress, 0, 1, &artifacts);
    // The line of a serial run (runner.cpp), which the parent finds by its case.
    const char* status = r.status == CaseStatus::Computed ? "done   " : r.status == CaseStatus::Skipped ? "skipped" : "FAILED ";
    std::cout << fmt::format("{} {}/{} [{}] {}\n", status, e.name, t.c->label, t.c->id, r.message);
    for (const auto& w : r.warnings) std::cout << fmt::format("        warning: {}\n", w);
    return r.status == CaseStatus::Failed ? 1 : 0;
  } catch (const std::exception& err) {
    std::cout << "error: " << err.what() << "\n";
    return 1;
  }
}

// The command line that starts the worker of `t` anew.
std::vector<std::string> worker_argv(const Task& t, const ParallelRun& parallel) {
  std::vector<std::string> argv = {parallel.program, "run", t.experiment->experiment.file.string()};
  argv.insert(argv.end(), parallel.worker_args.begin(), parallel.worker_args.end());
  if (t.c) argv.insert(argv.end(), {"--case", t.c->label});
  else argv.insert(argv.end(), {"--artifact", t.artifact->id});
  argv.insert(argv.end(), {"--threads", std::to_string(t.threads), "--quiet", "--worker"});
  return argv;
}

// Starts the worker of `t` with its stdout and stderr on a pipe; throws when it cannot.
//
// fork() copies only the calling thread. A child of a process with other threads (the loops'
// pool, core/thread_pool.h, once a loop has run on several threads; a library's thread pool)
// finds their mutexes as they were, perhaps held for ever, and the pool's bookkeeping counting
// threads it does not have. The parent of a parallel run computes nothing itself (it loads and
// validates the specs, hashes the complete cases, schedules, reads the pipes), so that it keeps
// one thread; then the child runs its task at once. A parent with threads starts each worker
// anew with exec instead (`lumiflow run SPEC --case LABEL --worker`, which reads and validates
// the spec again): loading a spec that asks for EXR or VDB fields loads the field codecs
// plugin, whose logging library (log4cplus, under OpenVDB) starts a pool of threads.
void start_worker(Task& t, const std::vector<Task>& tasks, const SolverRegistry& registry, const RunOptions& options,
                  const ParallelRun& parallel) {
  const bool in_process = threads_of_this_process() <= 1;
  if (!in_process && parallel.program.empty())
    throw std::logic_error(fmt::format(
        "cannot start the worker of {}: this process runs {} threads, so a forked worker would get only the "
        "calling one (with the others' locks as they were), and no program to start it anew was given",
        t.name, threads_of_this_process()));
  // Prepared before the fork: a child of a process with threads only calls exec.
  const std::vector<std::string> args = in_process ? std::vector<std::string>{} : worker_argv(t, parallel);
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error(std::string("cannot create a pipe: ") + std::strerror(errno));
  // What the parent has buffered would otherwise be written twice, once by the worker.
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw std::runtime_error(std::string("cannot start a worker process: ") + std::strerror(errno));
  }
  if (pid == 0) {
    ::dup2(fds[1], STDOUT_FILENO);
    ::dup2(fds[1], STDERR_FILENO);
    if (!in_process) {
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    ::close(fds[0]);
    ::close(fds[1]);
    for (const Task& other : tasks)
      if (other.state == TaskState::Running) ::close(other.fd);
    const int status = run_task_in_worker(t, registry, options);
    std::cout.flush();
    std::cerr.flush();
    std::fflush(nullptr);
    // Not exit(): the parent's static objects and exit handlers are the parent's to run.
    ::_exit(status);
  }
  ::close(fds[1]);
  ::fcntl(fds[0], F_SETFL, ::fcntl(fds[0], F_GETFL) | O_NONBLOCK);
  t.pid = pid;
  t.fd = fds[0];
  t.state = TaskState::Running;
  t.started = Clock::now();
}

// The first line of `text` that starts with `prefix`, without it.
std::optional<std::string> line_after(const std::string& text, const std::string& prefix) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(prefix, 0) == 0) return line.substr(prefix.size());
  return std::nullopt;
}

std::string last_line(const std::string& text) {
  std::string s = text;
  while (!s.empty() && s.back() == '\n') s.pop_back();
  const auto nl = s.rfind('\n');
  return nl == std::string::npos ? s : s.substr(nl + 1);
}

// What the worker's exit status and its case line say.
void finish(Task& t, int wait_status) {
  t.took = std::chrono::duration<double>(Clock::now() - t.started).count();
  t.state = TaskState::Done;
  const bool exited_ok = WIFEXITED(wait_status) && WEXITSTATUS(wait_status) == 0;
  if (!t.c) {
    t.status = exited_ok ? CaseStatus::Computed : CaseStatus::Failed;
    if (!exited_ok) {
      // The cases that need it fail with this message, as in a serial run; the log has no line of its own.
      t.message = line_after(t.output, "error: ").value_or(last_line(t.output));
      const std::string prefix = "artifact " + t.name + " (" + t.artifact->solver + ") failed: ";
      if (t.message.rfind(prefix, 0) == 0) t.message = t.message.substr(prefix.size());
      t.output.clear();
    }
    return;
  }
  const std::string key = fmt::format(" {}/{} [{}] ", t.experiment->experiment.name, t.c->label, t.c->id);
  std::istringstream in(t.output);
  for (std::string line; std::getline(in, line);) {
    const auto at = line.find(key);
    if (at == std::string::npos) continue;
    const std::string word = line.substr(0, line.find(' '));
    t.status = word == "done" ? CaseStatus::Computed : word == "skipped" ? CaseStatus::Skipped : CaseStatus::Failed;
    t.message = line.substr(at + key.size());
    return;
  }
  t.status = CaseStatus::Failed;
  t.message = WIFSIGNALED(wait_status)
                  ? fmt::format("the worker process was killed by signal {} ({})", WTERMSIG(wait_status), last_line(t.output))
                  : fmt::format("the worker process exited with status {}: {}", WEXITSTATUS(wait_status), last_line(t.output));
  t.output += fmt::format("FAILED  {}/{} [{}] {}\n", t.experiment->experiment.name, t.c->label, t.c->id, t.message);
}

}  // namespace

RunSummary run_experiments_parallel(const std::vector<LoadedExperiment>& experiments, const SolverRegistry& registry,
                                    const RunOptions& options, const ParallelRun& parallel, std::ostream& log) {
  RunSummary summary;
  check_store_writable(options.out_dir);
  if (const int removed = remove_leftovers(options.out_dir / kArtifactsDir); removed > 0)
    log << fmt::format("cleaned {}/: removed {} director{} left by killed runs\n", kArtifactsDir, removed,
                       removed == 1 ? "y" : "ies");
  CostEstimates estimates(options.out_dir);

  // The log, in a serial run's order: the artifacts, then each experiment's cases.
  std::vector<std::string> log_entries;      // text, once known
  std::vector<std::optional<std::size_t>> entry_task;  // the task that fills an entry
  std::vector<Task> tasks;
  std::map<std::string, std::size_t> artifact_task;  // id -> task
  // Each case's state, once (it hashes the case's files): complete ones are skipped, and
  // only the artifacts of the others are needed.
  std::map<const Case*, std::optional<CaseResult>> complete;
  std::set<std::string> needed;
  for (const auto& l : experiments)
    for (const auto& c : l.cases) {
      auto& state = complete[&c] = complete_case(l.experiment, c, options);
      if (!state)
        for (const auto& [name, a] : c.artifacts) needed.insert(a.id);
    }
  for (const auto& planned : planned_artifacts(experiments)) {
    const Artifact& a = *planned.artifact;
    if (!needed.count(a.id)) continue;
    const std::string where = fmt::format("{}/{}", kArtifactsDir, a.id);
    if (case_state(artifact_directory(options.out_dir, a.id)) == CaseState::Complete && !options.force) {
      ++summary.artifacts_reused;
      log_entries.push_back(fmt::format("artifact {} [{}] complete, reused\n", where, a.solver));
      entry_task.push_back(std::nullopt);
      continue;
    }
    Task t;
    t.artifact = &a;
    t.name = where;
    // The case a serial run computes it for (its manifest's first_needed_by).
    for (const auto& l : experiments)
      for (const auto& c : l.cases)
        if (!t.experiment && !complete.at(&c) &&
            std::any_of(c.artifacts.begin(), c.artifacts.end(), [&](const auto& named) { return named.second.id == a.id; })) {
          t.experiment = &l;
          t.needed_by = l.experiment.name + "/" + c.label;
        }
    t.seconds = estimates.artifact_seconds(a);
    t.threads = parallel.threads_per_case;
    artifact_task[a.id] = tasks.size();
    entry_task.push_back(tasks.size());
    log_entries.emplace_back();
    tasks.push_back(std::move(t));
  }
  for (const auto& l : experiments) {
    if (const int removed = remove_leftovers(options.out_dir / l.experiment.name); removed > 0) {
      log_entries.push_back(fmt::format("cleaned {}/: removed {} director{} left by killed runs\n", l.experiment.name,
                                        removed, removed == 1 ? "y" : "ies"));
      entry_task.push_back(std::nullopt);
    }
    for (const auto& c : l.cases) {
      if (const auto& done = complete.at(&c)) {
        ++summary.skipped;
        log_entries.push_back(fmt::format("skipped {}/{} [{}] {}\n", l.experiment.name, c.label, c.id, done->message));
        entry_task.push_back(std::nullopt);
        continue;
      }
      Task t;
      t.experiment = &l;
      t.c = &c;
      t.name = l.experiment.name + "/" + c.label;
      t.seconds = estimates.case_seconds(l.experiment, c, options.scale);
      t.memory_bytes = case_memory_bytes(l.experiment, c, registry);
      t.alone = runs_alone(l.experiment, c, options.scale);
      t.threads = t.alone ? parallel.exclusive_threads : parallel.threads_per_case;
      for (const auto& [name, a] : c.artifacts)
        if (auto it = artifact_task.find(a.id); it != artifact_task.end()) t.needs.push_back(it->second);
      entry_task.push_back(tasks.size());
      log_entries.emplace_back();
      tasks.push_back(std::move(t));
    }
  }

  std::vector<std::size_t> order(tasks.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return runs_before(tasks[a], tasks[b]); });

  // The ETA of the whole sweep: the estimates of what is left, spread over the jobs; a task
  // without an estimate counts as the mean time of those this run finished.
  double finished_seconds = 0;
  int finished_count = 0;
  auto eta = [&]() -> std::optional<double> {
    double left = 0;
    for (const Task& t : tasks) {
      if (t.state == TaskState::Done) continue;
      std::optional<double> s = t.seconds;
      if (!s && finished_count > 0) s = finished_seconds / finished_count;
      if (!s) return std::nullopt;
      if (t.state == TaskState::Running) *s = std::max(0.0, *s - std::chrono::duration<double>(Clock::now() - t.started).count());
      left += *s;
    }
    return left / std::max(1, std::min<int>(parallel.jobs, static_cast<int>(tasks.size())));
  };
  if (!options.quiet) {
    int known = 0;
    for (const Task& t : tasks) known += t.seconds.has_value();
    const auto first = eta();
    std::cerr << fmt::format("note: {} to compute, {} at once ({} thread(s) each){}\n",
                             tasks.size() == 1 ? std::string("1 task") : fmt::format("{} tasks", tasks.size()),
                             parallel.jobs, parallel.threads_per_case,
                             first ? fmt::format("; about {} from earlier runs in the store", format_duration(*first))
                                   : fmt::format("; ETA unknown ({} of {} never ran in this store)", tasks.size() - known,
                                                 tasks.size()));
  }

  Progress progress(!options.quiet && Progress::stderr_is_terminal());
  std::size_t logged = 0;
  auto flush_log = [&]() {
    while (logged < log_entries.size()) {
      if (const auto& owner = entry_task[logged]; owner && tasks[*owner].state != TaskState::Done) break;
      if (const auto& owner = entry_task[logged]) log_entries[logged] = tasks[*owner].output;
      progress.clear();
      log << log_entries[logged];
      ++logged;
    }
    log.flush();
  };
  flush_log();

  int running = 0, done = 0;
  bool alone_running = false;
  double running_memory = 0;
  while (done < static_cast<int>(tasks.size())) {
    // Start what may start, in priority order.
    for (std::size_t i : order) {
      Task& t = tasks[i];
      if (t.state != TaskState::Pending || running >= parallel.jobs || alone_running) continue;
      bool ready = true;
      for (std::size_t need : t.needs) {
        const Task& a = tasks[need];
        if (a.state != TaskState::Done) ready = false;
        else if (a.status == CaseStatus::Failed) {
          t.state = TaskState::Done;
          t.status = CaseStatus::Failed;
          t.message = fmt::format("artifact {} ({}) failed: {}", a.name, a.artifact->solver, a.message);
          t.output = fmt::format("FAILED  {} [{}] {}\n", t.name, t.c->id, t.message);
          ++done;
          break;
        }
      }
      if (t.state == TaskState::Done || !ready) continue;
      if (t.alone && running > 0) continue;
      if (running > 0 && running_memory + t.memory_bytes > options.limits.max_memory_bytes) continue;
      start_worker(t, tasks, registry, options, parallel);
      ++running;
      running_memory += t.memory_bytes;
      alone_running |= t.alone;
    }
    flush_log();
    if (done >= static_cast<int>(tasks.size())) break;

    // Read what the workers say; collect those that ended.
    std::vector<pollfd> fds;
    std::vector<std::size_t> owners;
    for (std::size_t i = 0; i < tasks.size(); ++i)
      if (tasks[i].state == TaskState::Running) {
        fds.push_back(pollfd{tasks[i].fd, POLLIN, 0});
        owners.push_back(i);
      }
    if (fds.empty()) throw std::logic_error("no task can start: an artifact task never finished");
    ::poll(fds.data(), fds.size(), 100);
    for (std::size_t k = 0; k < fds.size(); ++k) {
      if (!(fds[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      Task& t = tasks[owners[k]];
      char buf[8192];
      ssize_t n;
      while ((n = ::read(t.fd, buf, sizeof buf)) > 0) t.output.append(buf, static_cast<std::size_t>(n));
      if (n == 0 || (n < 0 && errno != EAGAIN && errno != EINTR)) {
        ::close(t.fd);
        int status = 0;
        while (::waitpid(t.pid, &status, 0) < 0 && errno == EINTR) {
        }
        finish(t, status);
        --running;
        ++done;
        running_memory -= t.memory_bytes;
        alone_running &= !t.alone;
        if (t.status == CaseStatus::Computed) {
          finished_seconds += t.took;
          ++finished_count;
        }
      }
    }
    if (progress.enabled()) {
      const auto left = eta();
      std::string line = fmt::format("[{}/{} done, ETA {}] running:", done, tasks.size(),
                                     left ? format_duration(*left) : std::string("unknown"));
      for (const Task& t : tasks)
        if (t.state == TaskState::Running)
          line += fmt::format(" {} {}", t.name, format_duration(std::chrono::duration<double>(Clock::now() - t.started).count()));
      progress.status(line);
    }
  }
  flush_log();
  progress.clear();

  for (const Task& t : tasks) {
    if (!t.c) {
      // A failed artifact fails the cases that need it; they are counted.
      summary.artifacts_computed += t.status != CaseStatus::Failed;
      continue;
    }
    switch (t.status) {
      case CaseStatus::Computed: ++summary.computed; break;
      case CaseStatus::Skipped: ++summary.skipped; break;
      case CaseStatus::Failed:
        ++summary.failed;
        summary.failures.push_back(fmt::format("{}: {}", t.name, t.message));
        break;
    }
  }
  return summary;
}

}  // namespace lumiflow::harness
