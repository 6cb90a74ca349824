#include "harness/parallel_runner.h"

#include <dirent.h>
#include <fcntl.h>
#include <fenv.h>
#include <fmt/format.h>
#include <malloc.h>
#include <poll.h>
#include <signal.h>
#include <sys/stat.h>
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
#include <locale>
#include <optional>
#include <set>
#include <sstream>

#include "core/thread_pool.h"
#include "harness/cost_estimate.h"

extern char** environ;

namespace lumiflow::harness {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

bool runs_alone(const Experiment& e, const Case& c, const std::string& scale) {
  return e.repeat_for(scale) > 1 || c.params.contains("threads");
}

namespace {

enum class TaskState { Pending, Running, Done };

// One task for a worker: a shared artifact or a case.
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
  std::string output;  // the worker's stdout and stderr while it ran the task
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

// The file descriptors this process has open.
std::set<int> open_descriptors() {
  std::set<int> out;
  DIR* dir = ::opendir("/proc/self/fd");
  if (!dir) return out;
  const int own = ::dirfd(dir);
  while (const dirent* e = ::readdir(dir))
    if (e->d_name[0] != '.' && std::atoi(e->d_name) != own) out.insert(std::atoi(e->d_name));
  ::closedir(dir);
  return out;
}

// What a task can change in the process that runs it and the next task must not see: a worker
// captures it when it is forked and puts it back after each task, so that every task starts
// from the state a fresh fork would give it. (Results never depend on the loops' thread count,
// or on the pool's threads that an earlier task started: core/parallel.h.)
class WorkerState {
 public:
  WorkerState()
      : directory_(::open(".", O_PATH | O_DIRECTORY | O_CLOEXEC)),
        mask_(::umask(0)),
        threads_(max_threads()),
        descriptors_(open_descriptors()) {
    ::umask(mask_);
    for (char** e = environ; e && *e; ++e) environment_.emplace_back(*e);
    ::fegetenv(&floating_point_);
    ::sigprocmask(SIG_SETMASK, nullptr, &signals_);
  }
  WorkerState(const WorkerState&) = delete;
  WorkerState& operator=(const WorkerState&) = delete;

  // Puts the state back; false when the task left a file open (a descriptor this worker did not
  // have when it was forked): such a worker ends, and a fresh fork replaces it.
  bool restore() {
    if (directory_ >= 0) (void)::fchdir(directory_);
    restore_environment();
    ::umask(mask_);
    ::fesetenv(&floating_point_);
    std::locale::global(locale_);
    ::sigprocmask(SIG_SETMASK, &signals_, nullptr);
    set_max_threads(threads_);
    for (std::ostream* s : {&std::cout, &std::cerr}) s->clear();
    ::malloc_trim(0);  // what the task freed goes back to the system, as at the task's exit
    const std::set<int> now = open_descriptors();
    return std::includes(descriptors_.begin(), descriptors_.end(), now.begin(), now.end());
  }

 private:
  void restore_environment() {
    std::size_t n = 0;
    bool same = true;
    for (char** e = environ; e && *e; ++e, ++n) same = same && n < environment_.size() && environment_[n] == *e;
    if (same && n == environment_.size()) return;
    ::clearenv();
    for (const std::string& entry : environment_) {
      const auto eq = entry.find('=');
      if (eq != std::string::npos) ::setenv(entry.substr(0, eq).c_str(), entry.c_str() + eq + 1, 1);
    }
  }

  int directory_;
  mode_t mask_;
  int threads_;
  std::set<int> descriptors_;
  std::vector<std::string> environment_;
  fenv_t floating_point_;
  sigset_t signals_;
  std::locale locale_;
};

// The task, in a worker: what a serial run does for it (runner.cpp), and only that: the parent
// has already checked the store and cleaned what killed runs left (a worker that cleaned again
// would remove the directories of siblings that crashed, and log it within its own case). Its
// log line (a failed artifact's, as "error: ...") goes to stdout, for the parent to read.
// Returns the task's status, 0 when it succeeded.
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

void flush_all_output() {
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
}

// Writes all of `text`; false when the other end is closed (the parent or the worker is gone).
// SIGPIPE is held back meanwhile, and taken if the write raised it, so that a closed pipe is
// an error returned here rather than a signal that ends this process.
bool write_all(int fd, const std::string& text) {
  sigset_t pipe_signal, previous;
  sigemptyset(&pipe_signal);
  sigaddset(&pipe_signal, SIGPIPE);
  sigset_t pending;
  ::sigpending(&pending);
  const bool was_pending = sigismember(&pending, SIGPIPE);
  ::pthread_sigmask(SIG_BLOCK, &pipe_signal, &previous);
  std::size_t written = 0;
  bool broken = false;
  while (written < text.size()) {
    const ssize_t n = ::write(fd, text.data() + written, text.size() - written);
    if (n > 0) written += static_cast<std::size_t>(n);
    else if (n < 0 && errno == EINTR) continue;
    else {
      broken = true;
      break;
    }
  }
  if (broken && errno == EPIPE && !was_pending) {
    const timespec now{0, 0};
    ::sigtimedwait(&pipe_signal, nullptr, &now);
  }
  ::pthread_sigmask(SIG_SETMASK, &previous, nullptr);
  return !broken;
}

// A forked worker's life: reads a task's index ("17\n") from `tasks_fd`, runs the task, puts its
// state back and writes "17 <status> <retires>\n" on `ends_fd` once everything the task printed
// is written to its output; ends when the task pipe closes (the run is over, or its parent is
// gone) or after a task that left a file open (retires 1: the parent sends it no more tasks).
[[noreturn]] void serve_tasks(int tasks_fd, int ends_fd, const std::vector<Task>& tasks, const SolverRegistry& registry,
                              const RunOptions& options) {
  WorkerState state;
  std::string received;
  while (true) {
    std::size_t nl;
    while ((nl = received.find('\n')) == std::string::npos) {
      char buf[64];
      const ssize_t n = ::read(tasks_fd, buf, sizeof buf);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) ::_exit(0);
      received.append(buf, static_cast<std::size_t>(n));
    }
    const std::size_t index = std::stoul(received.substr(0, nl));
    received.erase(0, nl + 1);
    const int status = index < tasks.size() ? run_task_in_worker(tasks[index], registry, options) : 2;
    flush_all_output();
    const bool clean = state.restore();
    if (!write_all(ends_fd, fmt::format("{} {} {}\n", index, status, clean ? 0 : 1)) || !clean) ::_exit(0);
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

// A worker process and the parent's ends of its pipes.
struct Worker {
  pid_t pid = -1;
  int tasks_fd = -1;   // task indices to run; -1 for a worker started anew (it runs one task)
  int output_fd = -1;  // its stdout and stderr
  int ends_fd = -1;    // "index status retires" per task it finished; -1 for a worker started anew
  std::optional<std::size_t> task;  // the task it runs
  std::string ends;    // read from ends_fd, not yet a whole line
};

// How a task ended: what its worker reported, or how the worker process ended.
struct TaskEnd {
  std::optional<int> reported;  // the task's status, as its worker wrote it
  int wait_status = 0;          // otherwise: the worker's, from waitpid
  bool ok() const { return reported ? *reported == 0 : WIFEXITED(wait_status) && WEXITSTATUS(wait_status) == 0; }
};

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

// What the task's end and its case line say.
void finish(Task& t, const TaskEnd& end) {
  t.took = std::chrono::duration<double>(Clock::now() - t.started).count();
  t.state = TaskState::Done;
  if (!t.c) {
    t.status = end.ok() ? CaseStatus::Computed : CaseStatus::Failed;
    if (!end.ok()) {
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
  const int w = end.wait_status;
  t.message = end.reported ? fmt::format("the task ended in its worker with status {}: {}", *end.reported, last_line(t.output))
              : WIFSIGNALED(w)
                  ? fmt::format("the worker process was killed by signal {} ({})", WTERMSIG(w), last_line(t.output))
                  : fmt::format("the worker process exited with status {}: {}", WEXITSTATUS(w), last_line(t.output));
  t.output += fmt::format("FAILED  {}/{} [{}] {}\n", t.experiment->experiment.name, t.c->label, t.c->id, t.message);
}

// Reads what is there (the pipe is non-blocking) into `into`; true once the pipe is closed.
bool drain(int fd, std::string& into) {
  char buf[8192];
  while (true) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n > 0) into.append(buf, static_cast<std::size_t>(n));
    else if (n < 0 && errno == EINTR) continue;
    else return n == 0 || errno != EAGAIN;
  }
}

// The workers of one run. fork() copies only the calling thread: a child of a process with
// other threads (the loops' pool, core/thread_pool.h, once a loop has run on several threads; a
// library's thread pool) finds their mutexes as they were, perhaps held for ever, and the
// pool's bookkeeping counting threads it does not have. The parent of a parallel run computes
// nothing itself (it loads and validates the specs, hashes the complete cases, schedules, reads
// the pipes; the field codecs are loaded by the workers that write fields, harness/fields/
// codecs.h), so it keeps one thread and forks every worker. A parent that has threads all the
// same starts each worker anew with exec, for one task (`lumiflow run SPEC --case LABEL
// --worker`, which reads and validates the spec again), or, without a program to start, refuses.
class WorkerPool {
 public:
  WorkerPool(std::vector<Task>& tasks, const SolverRegistry& registry, const RunOptions& options,
             const ParallelRun& parallel)
      : tasks_(tasks), registry_(registry), options_(options), parallel_(parallel) {}
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;
  // Idle workers read the end of their task pipe and exit; busy ones (the run failed) are killed.
  ~WorkerPool() {
    for (Worker& w : workers_) {
      if (w.task) ::kill(w.pid, SIGKILL);
      close_pipes(w);
      reap(w);
    }
  }

  // Runs task `i` on an idle worker, or on a new one; throws when none can be started.
  void start(std::size_t i) {
    Task& t = tasks_[i];
    t.output.clear();
    t.state = TaskState::Running;
    t.started = Clock::now();
    for (std::size_t k = 0; k < workers_.size(); ++k) {
      Worker& w = workers_[k];
      if (w.task || w.tasks_fd < 0) continue;
      if (write_all(w.tasks_fd, fmt::format("{}\n", i))) {
        w.task = i;
        return;
      }
      // It died while idle: gone, as its pipes will show; a fresh one takes the task.
      close_pipes(w);
      reap(w);
      workers_.erase(workers_.begin() + static_cast<std::ptrdiff_t>(k--));
    }
    if (threads_of_this_process() <= 1) fork_worker(i);
    else start_anew(i);
  }

  // Waits up to `timeout_ms` for the workers, reads what they print, and finishes the tasks
  // that ended; returns those tasks.
  std::vector<std::size_t> poll(int timeout_ms) {
    std::vector<pollfd> fds;
    for (const Worker& w : workers_) {
      fds.push_back(pollfd{w.output_fd, POLLIN, 0});
      if (w.ends_fd >= 0) fds.push_back(pollfd{w.ends_fd, POLLIN, 0});
    }
    std::vector<std::size_t> ended;
    if (fds.empty()) return ended;
    ::poll(fds.data(), fds.size(), timeout_ms);
    std::size_t at = 0;
    for (std::size_t k = 0; k < workers_.size(); ++k) {
      Worker& w = workers_[k];
      bool ready = fds[at++].revents != 0;
      if (w.ends_fd >= 0) ready |= fds[at++].revents != 0;
      if (ready && serve(w, ended)) workers_.erase(workers_.begin() + static_cast<std::ptrdiff_t>(k--));
    }
    return ended;
  }

 private:
  // Reads the worker's pipes; finishes its task when it ended. True when the worker is gone.
  bool serve(Worker& w, std::vector<std::size_t>& ended) {
    // The end lines first: everything the task printed was written before its end line, so
    // the output read after it holds all of it (and nothing of a next task, which has not
    // been sent).
    const bool ends_closed = w.ends_fd >= 0 && drain(w.ends_fd, w.ends);
    std::string output;
    const bool output_closed = drain(w.output_fd, output);
    if (w.task) tasks_[*w.task].output += output;
    for (std::size_t nl; (nl = w.ends.find('\n')) != std::string::npos;) {
      std::istringstream line(w.ends.substr(0, nl));
      w.ends.erase(0, nl + 1);
      std::size_t index = 0;
      int status = 1, retires = 0;
      line >> index >> status >> retires;
      if (retires && w.tasks_fd >= 0) {
        ::close(w.tasks_fd);  // no more tasks for it; it ends, and its pipes close
        w.tasks_fd = -1;
      }
      if (!w.task || *w.task != index) continue;
      finish(tasks_[index], TaskEnd{status, 0});
      ended.push_back(index);
      w.task.reset();
    }
    if (!ends_closed && !output_closed) return false;
    // The worker is gone (or, started anew, done): what it printed last, then how it ended.
    if (w.task) drain(w.output_fd, tasks_[*w.task].output);
    close_pipes(w);
    const int status = reap(w);
    if (w.task) {
      finish(tasks_[*w.task], TaskEnd{std::nullopt, status});
      ended.push_back(*w.task);
    }
    return true;
  }

  // The worker of task `i`, forked from this process: it runs tasks until its task pipe closes.
  void fork_worker(std::size_t i) {
    int tasks[2], output[2], ends[2];
    if (::pipe2(tasks, O_CLOEXEC) != 0) throw std::runtime_error(std::string("cannot create a pipe: ") + std::strerror(errno));
    if (::pipe2(output, O_CLOEXEC) != 0 || ::pipe2(ends, O_CLOEXEC) != 0) {
      const int err = errno;
      for (int fd : {tasks[0], tasks[1], output[0], output[1]}) ::close(fd);
      throw std::runtime_error(std::string("cannot create a pipe: ") + std::strerror(err));
    }
    // What this process has buffered would otherwise be written twice, once by the worker.
    flush_all_output();
    const pid_t pid = ::fork();
    if (pid < 0) {
      const int err = errno;
      for (int fd : {tasks[0], tasks[1], output[0], output[1], ends[0], ends[1]}) ::close(fd);
      throw std::runtime_error(std::string("cannot start a worker process: ") + std::strerror(err));
    }
    if (pid == 0) {
      ::dup2(output[1], STDOUT_FILENO);
      ::dup2(output[1], STDERR_FILENO);
      for (int fd : {tasks[1], output[0], output[1], ends[0]}) ::close(fd);
      // The other workers' pipes are theirs and this process's parent's: a worker that held
      // them would keep a sibling from seeing its task pipe close.
      for (Worker& other : workers_)
        for (int fd : {other.tasks_fd, other.output_fd, other.ends_fd})
          if (fd >= 0) ::close(fd);
      // Not exit(): the parent's static objects and exit handlers are the parent's to run.
      serve_tasks(tasks[0], ends[1], tasks_, registry_, options_);
    }
    for (int fd : {tasks[0], output[1], ends[1]}) ::close(fd);
    for (int fd : {output[0], ends[0]}) ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK);
    Worker w;
    w.pid = pid;
    w.tasks_fd = tasks[1];
    w.output_fd = output[0];
    w.ends_fd = ends[0];
    workers_.push_back(w);
    if (!write_all(w.tasks_fd, fmt::format("{}\n", i)))
      throw std::runtime_error("a worker process ended before its first task: " + tasks_[i].name);
    workers_.back().task = i;
  }

  // The worker of task `i` started anew with exec, which runs that task only.
  void start_anew(std::size_t i) {
    const Task& t = tasks_[i];
    if (parallel_.program.empty())
      throw std::logic_error(fmt::format(
          "cannot start the worker of {}: this process runs {} threads, so a forked worker would get only the "
          "calling one (with the others' locks as they were), and no program to start it anew was given",
          t.name, threads_of_this_process()));
    // Prepared before the fork: a child of a process with threads only calls exec.
    const std::vector<std::string> args = worker_argv(t, parallel_);
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error(std::string("cannot create a pipe: ") + std::strerror(errno));
    flush_all_output();
    const pid_t pid = ::fork();
    if (pid < 0) {
      ::close(fds[0]);
      ::close(fds[1]);
      throw std::runtime_error(std::string("cannot start a worker process: ") + std::strerror(errno));
    }
    if (pid == 0) {
      ::dup2(fds[1], STDOUT_FILENO);
      ::dup2(fds[1], STDERR_FILENO);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    ::close(fds[1]);
    ::fcntl(fds[0], F_SETFL, ::fcntl(fds[0], F_GETFL) | O_NONBLOCK);
    Worker w;
    w.pid = pid;
    w.output_fd = fds[0];
    w.task = i;
    workers_.push_back(w);
  }

  static void close_pipes(Worker& w) {
    for (int* fd : {&w.tasks_fd, &w.output_fd, &w.ends_fd})
      if (*fd >= 0) {
        ::close(*fd);
        *fd = -1;
      }
  }

  // Waits for the worker's process to end; its wait status.
  static int reap(Worker& w) {
    int status = 0;
    while (w.pid > 0 && ::waitpid(w.pid, &status, 0) < 0 && errno == EINTR) {
    }
    w.pid = -1;
    return status;
  }

  std::vector<Task>& tasks_;
  const SolverRegistry& registry_;
  const RunOptions& options_;
  const ParallelRun& parallel_;
  std::vector<Worker> workers_;
};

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

  WorkerPool workers(tasks, registry, options, parallel);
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
      workers.start(i);
      ++running;
      running_memory += t.memory_bytes;
      alone_running |= t.alone;
    }
    flush_log();
    if (done >= static_cast<int>(tasks.size())) break;

    // Read what the workers say; collect the tasks that ended.
    if (running == 0) throw std::logic_error("no task can start: an artifact task never finished");
    for (std::size_t i : workers.poll(100)) {
      const Task& t = tasks[i];
      --running;
      ++done;
      running_memory -= t.memory_bytes;
      alone_running &= !t.alone;
      if (t.status == CaseStatus::Computed) {
        finished_seconds += t.took;
        ++finished_count;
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
