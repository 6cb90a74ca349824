// Running experiments: load and validate every spec and case first, then run the cases
// in order, skipping complete ones, and report what happened.
#pragma once
#include <ostream>
#include <string>
#include <vector>

#include "harness/run_store.h"

namespace lumiflow::harness {

struct LoadedExperiment {
  Experiment experiment;
  std::vector<Case> cases;
};

// Throws SpecError on the first bad spec, before anything runs.
std::vector<LoadedExperiment> load_experiments(const std::vector<std::filesystem::path>& specs,
                                               const std::string& scale, const SolverRegistry& registry,
                                               const CaseLimits& limits = CaseLimits{});

struct RunSummary {
  int computed = 0, skipped = 0, failed = 0;
  std::vector<std::string> failures;
};

// Runs all cases (or only the one labelled `only_case`); one line per case on `log`.
RunSummary run_experiments(const std::vector<LoadedExperiment>& experiments, const SolverRegistry& registry,
                           const RunOptions& options, std::ostream& log, const std::string& only_case = "");

}  // namespace lumiflow::harness
