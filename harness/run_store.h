// The run store: results/<experiment>/<case-id>/ holds one case's outputs.
//
//   manifest.json  resolved parameters, spec hash, build and machine provenance, times
//   metrics.json   named scalar results (deterministic)
//   timings.json   wall/CPU times of phases (not deterministic)
//   <series>.csv   series; <image>.png (for viewing) and <image>.pfm (exact floats)
//   DONE           written last: the list of files with their SHA-256; a case without it
//                  is not complete, and one whose files no longer match it was tampered with
//
// A case is computed in a staging directory beside its final place and renamed into place
// at the end, so an interrupted run never leaves a case that looks complete, and --force
// never destroys a good case before its replacement is finished.
#pragma once
#include <filesystem>
#include <string>

#include "harness/spec.h"

namespace lumiflow::harness {

struct RunOptions {
  std::filesystem::path out_dir = "results";
  std::string scale = "quick";
  int threads = 0;  // 0: all hardware threads
  CaseLimits limits;
  bool force = false;
  bool quiet = false;
};

enum class CaseStatus { Computed, Skipped, Failed };

struct CaseResult {
  CaseStatus status = CaseStatus::Failed;
  std::filesystem::path dir;
  std::string message;  // why it failed, or the wall time
  double wall_seconds = 0;
  std::vector<std::string> warnings;  // the solver's, also in the manifest
};

std::filesystem::path case_directory(const RunOptions& options, const Experiment& e, const Case& c);

enum class CaseState { Incomplete, Complete, Tampered };
// Complete when DONE exists and every file it lists is present with its recorded SHA-256;
// Tampered when a file is present but differs.
CaseState case_state(const std::filesystem::path& dir);
bool case_is_complete(const std::filesystem::path& dir);

// Removes what killed runs left in an experiment's directory: `.staging-<id>-<pid>` (a case
// being computed) and `.old-<id>-<pid>` (a case being replaced by --force) whose process is
// gone. Returns how many were removed.
int remove_leftovers(const std::filesystem::path& experiment_dir);

// Runs one case (or skips it when complete and not forced). Never throws for solver
// failures: they are returned as Failed with the message (blow-ups name step and phase).
CaseResult run_case(const Experiment& e, const Case& c, const SolverRegistry& registry, const RunOptions& options,
                    Progress& progress, int index, int total);

// Reads a case's metrics.json.
Json read_metrics(const std::filesystem::path& case_dir);

}  // namespace lumiflow::harness
