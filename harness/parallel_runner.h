// `lumiflow run --jobs N`: up to N cases at once, each in a worker process, so that every
// case runs exactly as it would alone: its own threads, its own CPU clock, the same bits; a
// case that crashes takes only its worker down.
//
// The N workers are forked from the run's process once it has read and validated every spec
// and case, and each runs task after task (a case or a shared artifact): the parent writes a
// task's index on the worker's task pipe, the worker runs it, prints the task's log line on
// its output and writes the task's status on its end pipe. A fork costs about 15 ms of CPU
// (page faults, lazy binding); a worker pays it once. After each task a worker is put back
// into the state it was forked in (its directory, environment, file mask, floating-point
// environment, locale, signal mask and thread count; what the task freed goes back to the
// system), so that every task finds what a fresh fork would. A worker that a task left with a
// file open ends after that task, and one that dies (a crash, an abort, a kill) fails only the
// task it ran; a fresh fork replaces either. Only a parent that runs threads starts its
// workers anew, one per task (`lumiflow run SPEC --case LABEL --worker`, which reads and
// validates its spec again, about 25 ms; see parallel_runner.cpp).
//
// Order of work: the shared artifacts that a case to compute needs come first, then the
// cases, longest first (the estimate from earlier runs in the store, else the estimated
// memory); a case starts once its artifacts are complete. A case of a timed study (the spec
// asks for repetitions, or the case sets its own thread count) runs alone, with all the
// cores, so that no other case disturbs its timings. Cases start only while the memory
// estimates of those running stay within the memory limit.
//
// The log is what a serial run prints, in the same deterministic order (the artifacts, then
// every case as the specs list them), whatever order the workers finish in.
#pragma once
#include <ostream>
#include <string>
#include <vector>

#include "harness/runner.h"

namespace lumiflow::harness {

struct ParallelRun {
  int jobs = 2;               // cases at once
  int threads_per_case = 1;   // the threads of an ordinary case
  int exclusive_threads = 1;  // the threads of a case that runs alone
  // How a process with threads starts its workers anew (see parallel_runner.cpp): the lumiflow
  // binary, and the options every worker gets (--scale, --out, --max-memory, --force,
  // --if-locked ...). Without a program such a process cannot run workers.
  std::string program;
  std::vector<std::string> worker_args;
};

// A case of a timed study: its spec repeats it at this scale, or it sets its own threads.
bool runs_alone(const Experiment& e, const Case& c, const std::string& scale);

// Throws std::logic_error when this process runs threads and `parallel` names no program.
RunSummary run_experiments_parallel(const std::vector<LoadedExperiment>& experiments, const SolverRegistry& registry,
                                    const RunOptions& options, const ParallelRun& parallel, std::ostream& log);

}  // namespace lumiflow::harness
