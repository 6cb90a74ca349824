// The run store: results/<experiment>/<case-id>/ holds one case's outputs.
//
//   manifest.json  resolved parameters, spec hash, build and machine provenance, times
//   metrics.json   named scalar results (deterministic)
//   timings.json   wall/CPU times of phases, over the spec's repetitions (not deterministic;
//                  format: repeat.h)
//   <series>.csv   series; <image>.png (for viewing) and <image>.pfm (exact floats)
//   <name>.mp4     an animation (spec outputs.animations, when animation_frames > 0), encoded
//                  while the case runs (harness/video/); the manifest's "animations" describes it
//   scene.json     the scene file as the case used it, after the spec's scene_overrides
//                  (the manifest's "scenes" names its source and the values replaced)
//   DONE           written last: the list of files with their SHA-256; a case without it
//                  is not complete, and one whose files no longer match it was tampered with
//
// A case is computed in a staging directory beside its final place and renamed into place
// at the end, so an interrupted run never leaves a case that looks complete, and --force
// never destroys a good case before its replacement is finished.
//
// Shared artifacts (artifact.h) are written the same way to <store>/_artifacts/<id>/, with a
// manifest of their own; a case's manifest lists the artifacts it used under "artifacts".
#pragma once
#include <filesystem>
#include <map>
#include <optional>
#include <ostream>
#include <set>
#include <string>

#include "harness/spec.h"
#include "harness/store_lock.h"

namespace lumiflow::harness {

struct RunOptions {
  std::filesystem::path out_dir = "results";
  std::string scale = "quick";
  int threads = 0;  // 0: all hardware threads
  CaseLimits limits;
  bool force = false;
  bool quiet = false;
  std::string only_artifact;  // run: compute only the shared artifact with this id (plan's lines)
  LockPolicy lock;            // what to do when another process computes a case (store_lock.h)
  // A worker process of `run --jobs`: its parent computed the shared artifacts first (so
  // --force does not recompute them again) and logs their reuse itself.
  bool worker = false;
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
// gone. Returns how many were removed. <store>/_artifacts is cleaned the same way.
int remove_leftovers(const std::filesystem::path& experiment_dir);

// The shared artifacts of one run. An artifact missing from the store is computed when a
// case first needs it, under its lock (artifact_lock_file, store_lock.h), so that runs in
// parallel on one store compute it once; with --force it is recomputed once per run.
class ArtifactSupply {
 public:
  ArtifactSupply(const SolverRegistry& registry, const RunOptions& options, std::ostream& log, Progress& progress);
  // The outputs of every artifact case `c` needs, each complete in the store. Throws
  // std::runtime_error naming the artifact when one cannot be computed.
  std::map<std::string, StoredArtifact> provide(const Experiment& e, const Case& c, int index, int total);
  StoredArtifact provide(const Experiment& e, const Artifact& a, const std::string& needed_by, int index, int total);
  int computed() const { return computed_; }  // producer runs
  int reused() const { return reused_; }      // uses of an artifact already in the store

 private:
  const SolverRegistry& registry_;
  const RunOptions& options_;
  std::ostream& log_;
  Progress& progress_;
  std::set<std::string> ready_;                 // complete, and (under --force) recomputed by this run
  std::map<std::string, std::string> failed_;   // id -> why
  int computed_ = 0, reused_ = 0;
};

// Throws SpecError naming the directory when the run store cannot be created or written
// (a read-only directory or file system), before anything runs.
void check_store_writable(const std::filesystem::path& store);

// The directory that holds the spec's experiments/ folder (else the spec's own directory):
// the paths in manifests are relative to it.
std::filesystem::path spec_root(const std::filesystem::path& spec_file);

// The lock file of a case or of a shared artifact (store_lock.h).
std::filesystem::path case_lock_file(const RunOptions& options, const Experiment& e, const Case& c);
std::filesystem::path artifact_lock_file(const std::filesystem::path& store, const std::string& id);

// Skipped when the case is complete, timed at least as many times as the spec asks, and not
// forced: what run_case would return without computing; nullopt when it has to run.
std::optional<CaseResult> complete_case(const Experiment& e, const Case& c, const RunOptions& options);

// Runs one case (or skips it when complete and not forced, and timed at least as many times
// as the spec asks). Never throws for solver failures: they are returned as Failed with the
// message (blow-ups name step and phase). The case is computed under its lock: when another
// process holds it, this one waits and then skips the case that process completed (or, with
// WhenLocked::Skip, skips it at once). The artifacts the case needs come from `artifacts`
// (a supply of its own when null).
CaseResult run_case(const Experiment& e, const Case& c, const SolverRegistry& registry, const RunOptions& options,
                    Progress& progress, int index, int total, ArtifactSupply* artifacts = nullptr);

// Reads a case's metrics.json.
Json read_metrics(const std::filesystem::path& case_dir);

}  // namespace lumiflow::harness
