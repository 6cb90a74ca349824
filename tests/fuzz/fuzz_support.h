// Deterministic fuzzing of lumiflow's loaders: mutators, targets, the isolated oracle.
//
// Targets (what is mutated -> what is called):
//   spec          experiments/<family>/<name>.json  -> harness::load_experiment + expand_cases
//                                                      (quick and full)
//   render_scene  experiments/scenes/render/*.json  -> render::load_scene
//   scn           experiments/scenes/render/*.scn   -> render::load_scene (parse_scn)
//   obj           tests/fuzz/corpus/obj/*.obj       -> render::load_obj
//   euler_scene   experiments/scenes/euler/*.json   -> the specs that use it, through the spec loader
//   sph_scene     experiments/scenes/sph/*.json     -> the same for SPH
//   render_spec_scene  experiments/scenes/render/*.{json,scn} -> the same for the render
//                 specs (their drivers read the scene to validate a case)
//
// Each call runs in a forked child with a watchdog (alarm) and an address-space limit, so a
// crash, a hang or an allocation that was not estimated first is reported with the mutant,
// and the next mutant starts from a clean process. The oracle: the loader returns, or throws a
// std::exception whose message is non-empty and names the mutated file. std::bad_alloc is a
// failure (memory must be estimated before it is allocated).
//
// Every mutant is a pure function of (seed, target, index): Rng(seed, {target, index}).
#pragma once
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/rng.h"
#include "harness/solver.h"

namespace lumiflow::fuzz {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------
// Targets and seeds

enum class Target { Spec, RenderScene, Scn, Obj, EulerScene, SphScene, RenderSpecScene };
inline constexpr Target kAllTargets[] = {Target::Spec,       Target::RenderScene, Target::Scn,           Target::Obj,
                                         Target::EulerScene, Target::SphScene,    Target::RenderSpecScene};
// The targets that mutate a scene file and load it through the specs that use it.
inline bool through_spec(Target t) {
  return t == Target::EulerScene || t == Target::SphScene || t == Target::RenderSpecScene;
}

std::string target_name(Target t);
std::optional<Target> target_from_name(const std::string& name);

// One seed input (or one regression file): its text and where it goes in the workspace.
struct Seed {
  Target target = Target::Spec;
  std::string label;        // for messages: "render/whitted_cornell.json"
  std::string text;         // the original content
  std::string ext;          // ".json", ".scn", ".obj"
  // spec and the scene targets through a spec: the spec that is loaded
  // (experiments/<family>/<stem>.json)
  std::string spec_family, spec_stem;
  // every target but spec: the mutated file, relative to experiments/
  std::string file_rel;
};

// A private copy of experiments/ (plus the fuzz corpus and a FIFO) in a temporary directory,
// so that mutants sit where the originals sat and keep finding the files they reference.
class Workspace {
 public:
  // source_dir: the repository root (holds experiments/ and tests/fuzz/corpus/).
  explicit Workspace(const fs::path& source_dir);
  ~Workspace();
  Workspace(const Workspace&) = delete;
  Workspace& operator=(const Workspace&) = delete;

  const fs::path& root() const { return root_; }
  fs::path experiments() const { return root_ / "experiments"; }
  const fs::path& source_dir() const { return source_; }

  // The shipped inputs of a target (its seed corpus).
  std::vector<Seed> seeds(Target t) const;

 private:
  fs::path source_, root_;
};

// ---------------------------------------------------------------------------------------------
// Mutations

// Structure-aware: parses `seed_json`, applies 1-3 tree mutations (extreme numbers as text,
// wrong types, 30,000-character strings, empty containers, deleted keys, items duplicated up to
// 100,000 times, 100,000-deep nesting, unknown keys, hostile paths) and prints it again;
// sometimes adds a byte-level mutation on top.
std::string mutate_json(const std::string& seed_json, Rng& rng);

// Byte- and line-level: bit flips, inserted tokens (nan, inf, 1e308, abc, 0x10, huge and
// negative indices, format keywords), deleted ranges, truncation, lines duplicated many times.
enum class TextDialect { Json, Scn, Obj };
std::string mutate_bytes(const std::string& text, Rng& rng, TextDialect dialect);

// The mutant number `index` of `target` for base seed `seed`, from `seeds` (the seed used is
// reported in `seed_index`).
std::string make_mutant(Target target, const std::vector<Seed>& seeds, std::uint64_t seed, std::uint64_t index,
                        std::size_t& seed_index);

// ---------------------------------------------------------------------------------------------
// The oracle

struct Limits {
  int timeout_s = 4;                     // watchdog per loader call (a hang beyond it fails)
  std::size_t memory_mb = 2048;          // address-space limit of the child (not under ASan)
  bool quiet = true;                     // child's stdout/stderr to /dev/null
  static Limits from_env();              // LUMIFLOW_FUZZ_TIMEOUT_S, LUMIFLOW_FUZZ_MEM_MB, LUMIFLOW_FUZZ_VERBOSE
};

struct Outcome {
  enum Kind {
    Accepted,         // the loader returned
    Rejected,         // a std::exception with a message naming the file: fine
    Crash,            // the child died of a signal (SIGSEGV, SIGABRT, ...) or exited by itself
    Hang,             // the watchdog fired
    BadAlloc,         // std::bad_alloc escaped (no estimate before allocating)
    NonStdException,  // something not derived from std::exception was thrown
    EmptyMessage,     // a std::exception with an empty what()
    NoFile,           // the message does not name the mutated file
  };
  Kind kind = Accepted;
  std::string message;  // what(), the signal, ...
  bool failed() const { return kind != Accepted && kind != Rejected; }
};
std::string kind_name(Outcome::Kind k);

// Runs `call` in a forked child under `limits`; `names`: strings of which the message of an
// exception must contain one (the mutated file's path).
Outcome run_isolated(const std::function<void()>& call, const std::vector<std::string>& names, const Limits& limits);

// Writes `text` where `seed` belongs in the workspace, runs the target's loader on it in a child,
// and puts the original back.
Outcome check_input(Workspace& ws, const harness::SolverRegistry& registry, const Seed& seed, const std::string& text,
                    const Limits& limits);

// The loader call of a target, in this process (for libFuzzer): throws what the loader throws.
// Returns the path the text was written to.
fs::path write_input(Workspace& ws, const Seed& seed, const std::string& text);
void call_loader(Workspace& ws, const harness::SolverRegistry& registry, const Seed& seed, const fs::path& written);
std::vector<std::string> names_for(Workspace& ws, const Seed& seed, const fs::path& written);

// ---------------------------------------------------------------------------------------------
// Regressions and findings

// A regression file (tests/fuzz/regressions/<target>/<file>) as a Seed whose text is the file.
// Names: spec: <family>--<stem>--<tag>.json;  euler_scene, sph_scene, render_spec_scene:
// <spec family>--<spec stem>--<scene stem>--<tag>.<ext> (the scene file
// experiments/scenes/<euler|sph|render>/<scene stem>.<ext>);  render_scene, scn, obj: <tag>.<ext>.
Seed regression_seed(Target target, const fs::path& file);
// The outcome <file>.expect names ("rejected", "accepted"), or "" when there is none.
std::string expected_outcome(const fs::path& file);
// The file name a mutant of `seed` gets when saved (so it can be copied to regressions/).
std::string regression_file_name(const Seed& seed, const std::string& tag);

// The failure's kind and message without the workspace path, digits and quoted text (groups findings).
std::string failure_signature(const Outcome& o, const std::string& workspace_root);

// Shrinks `text` (lines, then bytes) while check_input keeps failing the same way; at most
// `max_tests` loader calls.
std::string minimize(Workspace& ws, const harness::SolverRegistry& registry, const Seed& seed, const std::string& text,
                     const Outcome& failure, const Limits& limits, int max_tests = 1500);

}  // namespace lumiflow::fuzz
