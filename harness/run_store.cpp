#include "harness/run_store.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <algorithm>
#include <chrono>
#include <ctime>
#include <exception>
#include <sstream>

#include "harness/atomic_file.h"
#include "core/parallel.h"
#include "harness/sha256.h"
#include "harness/build_info.h"
#include "harness/repeat.h"
#include "harness/fields/exr_file.h"
#include "harness/fields/vdb_file.h"
#include "harness/fields/vtk_file.h"
#include "harness/video/animation_writer.h"

namespace lumiflow::harness {

namespace fs = std::filesystem;

fs::path case_directory(const RunOptions& options, const Experiment& e, const Case& c) {
  return options.out_dir / e.name / c.id;
}

CaseState case_state(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_regular_file(dir / "DONE", ec)) return CaseState::Incomplete;
  try {
    const Json done = Json::parse(read_file(dir / "DONE"));
    const Json& sha = done.at("sha256");
    for (const auto& f : done.at("files")) {
      const std::string name = f.get<std::string>();
      if (!fs::is_regular_file(dir / name, ec)) return CaseState::Incomplete;
      if (sha256_file(dir / name) != sha.at(name).get<std::string>()) return CaseState::Tampered;
    }
    return CaseState::Complete;
  } catch (const std::exception&) {
    return CaseState::Incomplete;  // an unreadable DONE, or one written before outputs were hashed
  }
}

bool case_is_complete(const fs::path& dir) { return case_state(dir) == CaseState::Complete; }

Json read_metrics(const fs::path& case_dir) {
  const fs::path file = case_dir / "metrics.json";
  Json metrics;
  try {
    metrics = parse_json_file(file);
  } catch (const SpecError& e) {
    throw std::runtime_error(std::string(e.what()) + " (a result file; rerun the case with --force)");
  }
  if (!metrics.is_object())
    throw std::runtime_error(file.string() + ": expected an object of metrics (a result file; rerun the case with --force)");
  return metrics;
}

namespace {

double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

}  // namespace

// The pid that a ".staging-<id>-<pid>" or ".old-<id>-<pid>" directory name ends with, or 0.
pid_t leftover_owner(const std::string& name) {
  for (const std::string prefix : {".staging-", ".old-"}) {
    if (name.rfind(prefix, 0) != 0) continue;
    const auto dash = name.rfind('-');
    if (dash == std::string::npos || dash < prefix.size()) return 0;
    const std::string digits = name.substr(dash + 1);
    if (digits.empty() || digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) return 0;
    return static_cast<pid_t>(std::stol(digits));
  }
  return 0;
}

int remove_leftovers(const fs::path& experiment_dir) {
  std::error_code ec;
  int removed = 0;
  if (!fs::is_directory(experiment_dir, ec)) return 0;
  std::vector<fs::path> stale;
  for (const auto& entry : fs::directory_iterator(experiment_dir, ec)) {
    const std::string name = entry.path().filename().string();
    const pid_t pid = leftover_owner(name);
    if (pid <= 0) continue;
    // A directory is computed only under its id's lock, so a live lock (of any host sharing
    // the store) keeps it; without one, this machine's process that made it is asked.
    const std::string prefix = name.rfind(".staging-", 0) == 0 ? ".staging-" : ".old-";
    const std::string id = name.substr(prefix.size(), name.rfind('-') - prefix.size());
    if (const auto holder = read_lock(experiment_dir / (".lock-" + id)); holder && !lock_is_stale(*holder, LockPolicy{}.stale_after))
      continue;
    if (pid != ::getpid() && ::kill(pid, 0) != 0 && errno == ESRCH) stale.push_back(entry.path());
  }
  for (const auto& p : stale) {
    fs::remove_all(p, ec);
    removed += !ec;
  }
  return removed;
}

namespace {

Json display_name(Display d) {
  switch (d) {
    case Display::Linear: return "linear";
    case Display::Sqrt: return "sqrt";
    case Display::Srgb: return "srgb";
  }
  return "linear";
}

Image display_transform(const Image& in, Display d) {
  Image out = in;
  for (float& v : out.values()) {
    if (!std::isfinite(v) || v < 0) v = 0;
    if (d == Display::Sqrt) v = std::sqrt(v);
    else if (d == Display::Srgb) v = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
  }
  return out;
}

// Whether a case's parameters ask for animation frames (animation_frames above 0): only then
// does it write the spec's outputs.animations.
bool animation_frames_asked(const Json& params) {
  const auto it = params.find("animation_frames");
  return it != params.end() && it->is_number() && it->get<double>() > 0;
}

std::vector<std::string> missing_outputs(const Experiment& e, const CaseOutputs& out) {
  std::vector<std::string> missing;
  for (const auto& m : e.metrics)
    if (!out.metrics().count(m)) missing.push_back("metric " + m);
  for (const auto& s : e.series)
    if (!out.all_series().count(s)) missing.push_back("series " + s);
  for (const auto& i : e.images)
    if (!out.images().count(i)) missing.push_back("image " + i);
  for (const auto& f : e.fields)
    if ((f == "exr" && out.images().empty()) || (f == "vdb" && out.grid_frames().empty()) ||
        (f == "vtk" && out.particle_frames().empty()))
      missing.push_back("field output " + f + " (this solver gives no " +
                        (f == "exr" ? "image" : f == "vdb" ? "3D grid" : "particles") + ")");
  return missing;
}

// The field outputs a spec asked for (outputs.fields), written through `put`.
template <class Put>
void write_fields(const std::vector<std::string>& fields, const CaseOutputs& out,
                  const std::map<std::string, std::string>& exr_attributes, Put&& put) {
  auto wants = [&](const char* f) { return std::find(fields.begin(), fields.end(), f) != fields.end(); };
  if (wants("exr"))
    for (const auto& [name, entry] : out.images()) put(name + ".exr", encode_exr(entry.image, entry.variance, exr_attributes));
  if (wants("vtk"))
    for (const auto& [name, frames] : out.particle_frames()) {
      std::vector<std::pair<double, std::string>> collection;
      for (std::size_t k = 0; k < frames.size(); ++k) {
        const std::string file = fmt::format("{}_{:04d}.vtu", name, k);
        put(file, encode_vtu(frames[k]));
        collection.emplace_back(frames[k].time, file);
      }
      put(name + ".pvd", encode_pvd(collection));
    }
  if (wants("vdb"))
    for (const auto& [name, frames] : out.grid_frames())
      for (std::size_t k = 0; k < frames.size(); ++k) put(fmt::format("{}_{:04d}.vdb", name, k), encode_vdb(frames[k]));
}

// Writes every output into `dir` and returns the file names (DONE not included).
std::vector<std::string> write_outputs(const fs::path& dir, const CaseOutputs& out, const std::vector<std::string>& fields,
                                       const std::map<std::string, std::string>& exr_attributes) {
  std::vector<std::string> files;
  auto put = [&](const std::string& name, std::string_view content) {
    write_file_atomic(dir / name, content);
    files.push_back(name);
  };
  Json metrics = Json::object();
  for (const auto& [k, v] : out.metrics()) {
    if (!std::isfinite(v)) throw std::runtime_error("metric '" + k + "' is not finite (" + std::to_string(v) + ")");
    metrics[k] = v;
  }
  put("metrics.json", metrics.dump(2) + "\n");
  for (const auto& [name, s] : out.all_series()) put(name + ".csv", s.to_csv());
  for (const auto& [name, entry] : out.images()) {
    for (float v : entry.image.values())
      if (!std::isfinite(v)) throw std::runtime_error("image '" + name + "' has a non-finite pixel");
    put(name + ".pfm", encode_pfm(entry.image));
    put(name + ".png", encode_png(display_transform(entry.image, entry.display)));
    if (!entry.variance.empty()) put(name + ".var.pfm", encode_pfm(entry.variance));
  }
  write_fields(fields, out, exr_attributes, put);
  for (const auto& [name, used] : out.scenes()) put(name + ".json", used.document.dump(2) + "\n");
  return files;
}

}  // namespace

fs::path spec_root(const fs::path& spec_file) {
  const fs::path spec = fs::absolute(spec_file).lexically_normal();
  for (fs::path dir = spec.parent_path(); !dir.empty() && dir != dir.root_path(); dir = dir.parent_path())
    if (dir.filename() == "experiments") return dir.parent_path();
  return spec.parent_path();
}

namespace {

// Paths in manifests are relative to the spec root, so a store computed on another machine,
// or from another directory, and copied back describes the same files in the same words. A
// file outside the root keeps its absolute path.
std::string manifest_path(const fs::path& file, const fs::path& root) {
  const fs::path abs = fs::absolute(file).lexically_normal();
  const fs::path rel = abs.lexically_relative(root);
  if (rel.empty() || *rel.begin() == "..") return abs.string();
  return rel.string();
}

// What one computation runs: a solver on parameters (read against base_dir) with a seed.
struct Computation {
  const SolverInfo& solver;
  const Json& params;
  fs::path base_dir;
  std::uint64_t rng_seed = 0;
  std::string id;  // names the staging directory
  int repeat = 1;
  const Experiment* declared = nullptr;  // the outputs a case must produce (none for an artifact)
  const std::map<std::string, StoredArtifact>* artifacts = nullptr;
  fs::path root;  // the spec root: the manifest's paths are relative to it
};

struct Computed {
  double wall_seconds = 0;  // of the first repetition
  std::vector<std::string> warnings;
  bool completed_elsewhere = false;  // another run put the same bits into place first
};

// Runs the computation `repeat` times (the same bits each time), writes its outputs, its
// timings, `manifest` (with the times, threads and images added) and DONE into a staging
// directory beside `final_dir`, and swaps that into place; an older complete copy is
// removed only afterwards. Throws when anything fails, leaving no staging directory.
Computed compute_into(const Computation& comp, const fs::path& final_dir, Json manifest, const RunOptions& options,
                      Progress& progress, int index, int total, const std::string& progress_label) {
  const fs::path parent = final_dir.parent_path();
  fs::create_directories(parent);
  const fs::path staging = parent / fmt::format(".staging-{}-{}", comp.id, ::getpid());
  std::error_code ec;
  fs::remove_all(staging, ec);
  fs::create_directories(staging);
  Computed result;
  try {
    const int threads = options.threads > 0 ? options.threads : static_cast<int>(::sysconf(_SC_NPROCESSORS_ONLN));
    const std::string started = utc_timestamp();
    const auto load_before = load_average();
    TimingRuns timings;
    CaseOutputs outputs;
    double first_cpu = 0;
    // The videos (outputs.animations): asked for by the spec, made when the case's
    // animation_frames is above 0; the first repetition streams its frames to the encoder.
    const std::vector<std::string> animated =
        comp.declared && animation_frames_asked(comp.params) ? comp.declared->animations : std::vector<std::string>{};
    if (!animated.empty() && !program_available("ffmpeg"))
      throw std::runtime_error(fmt::format(
          "experiment {} asks for the animation output '{}' (outputs.animations, animation_frames {}), which needs "
          "ffmpeg: it is not installed (not found on PATH); install it with scripts/install-deps.sh",
          comp.declared->name, animated.front(), comp.params.at("animation_frames").dump()));
    AnimationWriter animations(staging, animated, progress_label);
    for (int rep = 0; rep < comp.repeat; ++rep) {
      CaseOutputs this_run;
      if (rep == 0) this_run.set_animation_sink(&animations);
      progress.start_case(index, total, comp.repeat > 1 ? fmt::format("{} (run {}/{})", progress_label, rep + 1, comp.repeat)
                                                        : progress_label);
      const auto wall0 = std::chrono::steady_clock::now();
      const double cpu0 = process_cpu_seconds();
      {
        ThreadScope scope(threads);
        CaseContext ctx{threads, comp.rng_seed, options.scale, comp.base_dir, this_run, progress, comp.artifacts,
                        comp.declared ? comp.declared->fields : std::vector<std::string>{}, animated};
        ParamReader reader(comp.params, "", comp.base_dir);
        comp.solver.run(reader, ctx);
      }
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
      const double cpu = process_cpu_seconds() - cpu0;
      progress.end_case();
      timings.add(this_run, wall, cpu);
      if (rep == 0) {
        result.wall_seconds = wall;
        first_cpu = cpu;
        outputs = std::move(this_run);
      } else if (const std::string d = first_difference(outputs, this_run); !d.empty()) {
        throw std::runtime_error(fmt::format(
            "repetition {} of {} did not give the same bits as the first ({}): a repeated case must be "
            "deterministic; look for a race or a random number without a fixed seed",
            rep + 1, comp.repeat, d));
      }
    }
    if (comp.declared) {
      if (auto missing = missing_outputs(*comp.declared, outputs); !missing.empty()) {
        std::string list;
        for (const auto& m : missing) list += (list.empty() ? "" : ", ") + m;
        throw std::runtime_error("the solver did not produce the declared outputs: " + list);
      }
    }
    // The OpenEXR files carry what made the image (the attributes its viewers show).
    std::map<std::string, std::string> exr_attributes = {{"rng_seed", std::to_string(comp.rng_seed)},
                                                         {"commit", provenance_json().value("git_commit", "")}};
    for (const char* key : {"integrator", "spp"})
      if (comp.params.contains(key)) exr_attributes[key] = comp.params.at(key).is_string() ? comp.params.at(key).get<std::string>()
                                                                                        : comp.params.at(key).dump();
    std::vector<std::string> files =
        write_outputs(staging, outputs, comp.declared ? comp.declared->fields : std::vector<std::string>{}, exr_attributes);
    for (const auto& name : animated)
      if (!animations.has(name))
        throw std::runtime_error("the solver did not produce the declared animation " + name +
                                 " (animation_frames is set, but it gave no frame)");
    for (const auto& video : animations.finish()) files.push_back(video);
    write_file_atomic(staging / "timings.json", timings.document(comp.repeat, load_before, load_average()).dump(2) + "\n");
    files.push_back("timings.json");

    Json images = Json::object();
    for (const auto& [name, entry] : outputs.images())
      images[name] = {{"width", entry.image.width()}, {"height", entry.image.height()},
                      {"channels", entry.image.channels()}, {"display", display_name(entry.display)},
                      {"has_variance", !entry.variance.empty()}};
    manifest["repeat"] = comp.repeat;
    manifest["threads"] = threads;
    manifest["started_utc"] = started;
    manifest["wall_seconds"] = result.wall_seconds;
    manifest["cpu_seconds"] = first_cpu;
    manifest["images"] = images;
    manifest["animations"] = animations.manifest();
    // The scenes as the case used them (their files beside this one) and what the spec's
    // overrides replaced in each.
    Json scenes = Json::object();
    for (const auto& [name, used] : outputs.scenes())
      scenes[name] = {{"file", name + ".json"}, {"source", manifest_path(used.file, comp.root)},
                      {"overridden", used.overridden}};
    manifest["scenes"] = scenes;
    manifest["warnings"] = outputs.warnings();
    manifest["build"] = provenance_json();
    write_file_atomic(staging / "manifest.json", manifest.dump(2) + "\n");
    files.push_back("manifest.json");
    // DONE, written last, lists every file with its SHA-256, so a result edited afterwards
    // is noticed (and recomputed) instead of being taken as complete.
    Json sha = Json::object();
    for (const auto& f : files) sha[f] = sha256_file(staging / f);
    write_file_atomic(staging / "DONE", Json{{comp.declared ? "case_id" : "artifact_id", comp.id}, {"files", files}, {"sha256", sha}}.dump() + "\n");

    // Swap the finished directory into place; an older complete one is removed only afterwards.
    const fs::path old = parent / fmt::format(".old-{}-{}", comp.id, ::getpid());
    if (fs::exists(final_dir)) fs::rename(final_dir, old, ec);
    fs::rename(staging, final_dir, ec);
    if (ec) {
      // Another run (e.g. a parallel ctest) finished the same id first: same id, same bits,
      // so its complete copy stands and this one is dropped.
      if (!case_is_complete(final_dir)) throw fs::filesystem_error("cannot move the results into place", staging, final_dir, ec);
      fs::remove_all(staging, ec);
      result.completed_elsewhere = true;
    }
    fs::remove_all(old, ec);
    result.warnings = outputs.warnings();
  } catch (...) {
    progress.end_case();
    fs::remove_all(staging, ec);
    throw;
  }
  return result;
}

// The message of a failed computation.
std::string failure_message(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const std::bad_alloc&) {
    return "out of memory while computing the case: an allocation its memory estimate did not foresee, "
           "or other processes hold the memory (lower the parameters that size it)";
  } catch (const std::exception& err) {
    return err.what();  // a BlowUpError names the step, the phase and the cause
  } catch (...) {
    return "an unknown exception";
  }
}

int timed_repetitions(const fs::path& case_dir) {
  try {
    return stored_repeat(Json::parse(read_file(case_dir / "timings.json")));
  } catch (const std::exception&) {
    return 0;
  }
}

}  // namespace

ArtifactSupply::ArtifactSupply(const SolverRegistry& registry, const RunOptions& options, std::ostream& log,
                               Progress& progress)
    : registry_(registry), options_(options), log_(log), progress_(progress) {}

StoredArtifact ArtifactSupply::provide(const Experiment& e, const Artifact& a, const std::string& needed_by, int index,
                                       int total) {
  const fs::path dir = artifact_directory(options_.out_dir, a.id);
  const std::string where = fmt::format("{}/{}", kArtifactsDir, a.id);
  if (auto it = failed_.find(a.id); it != failed_.end())
    throw std::runtime_error(fmt::format("artifact {} ({}) failed: {}", where, a.solver, it->second));
  StoredArtifact stored(a.id, a.solver, dir);
  if (ready_.count(a.id)) {
    ++reused_;
    return stored;
  }
  const bool reuse_complete = !(options_.force && !options_.worker);
  // A complete artifact never changes (it is renamed into place whole), so it is reused
  // without its lock: the workers of a parallel run that start together do not queue on it.
  if (reuse_complete && case_state(dir) == CaseState::Complete) {
    ready_.insert(a.id);
    ++reused_;
    if (!options_.worker) log_ << fmt::format("artifact {} [{}] complete, reused\n", where, a.solver);
    return stored;
  }
  fs::create_directories(dir.parent_path());
  // Artifacts are always waited for: the cases that need one cannot run without it.
  LockPolicy wait = options_.lock;
  wait.when_locked = WhenLocked::Wait;
  const auto lock = StoreLock::acquire(artifact_lock_file(options_.out_dir, a.id), wait, log_, "artifact " + where);
  const CaseState state = case_state(dir);
  if (state == CaseState::Complete && reuse_complete) {
    ready_.insert(a.id);
    ++reused_;
    if (!options_.worker) log_ << fmt::format("artifact {} [{}] complete, reused\n", where, a.solver);
    return stored;
  }
  const SolverInfo* producer = registry_.find(a.solver);
  const fs::path root = spec_root(e.file);
  Json deps = Json::array();
  for (std::size_t i = 0; i < a.dependencies.size(); ++i)
    deps.push_back({{"path", manifest_path(a.dependencies[i], root)}, {"sha256", a.dependency_sha256[i]}});
  Json manifest = {
      {"artifact_id", a.id},
      {"solver", a.solver},
      {"solver_version", a.solver_version},
      {"family", producer ? producer->family : ""},
      {"params", a.params},
      {"rng_seed", a.rng_seed},
      {"spec_dir", manifest_path(a.base_dir, root)},
      {"input_files", deps},
      {"scale", options_.scale},
      {"first_needed_by", needed_by},
      {"needed_by_spec", manifest_path(e.file, root)},
  };
  try {
    if (!producer) throw std::logic_error("its producer " + a.solver + " is not registered");
    const Computation comp{*producer, a.params, a.base_dir, a.rng_seed, a.id, 1, nullptr, nullptr, root};
    const Computed done = compute_into(comp, dir, std::move(manifest), options_, progress_, index, total,
                                       fmt::format("{} for {}", where, needed_by));
    ++computed_;
    ready_.insert(a.id);
    log_ << fmt::format("artifact {} [{}] computed in {:.2f} s for {}{}{}\n", where, a.solver, done.wall_seconds, needed_by,
                        state == CaseState::Tampered ? " (recomputed: a file differed from its recorded SHA-256)" : "",
                        done.completed_elsewhere ? " (another run completed it first)" : "");
    for (const auto& w : done.warnings) log_ << fmt::format("        warning: {}\n", w);
    log_.flush();
  } catch (...) {
    const std::string why = failure_message(std::current_exception());
    failed_[a.id] = why;
    throw std::runtime_error(fmt::format("artifact {} ({}) failed: {}", where, a.solver, why));
  }
  return stored;
}

std::map<std::string, StoredArtifact> ArtifactSupply::provide(const Experiment& e, const Case& c, int index, int total) {
  std::map<std::string, StoredArtifact> out;
  for (const auto& [name, a] : c.artifacts)
    out.emplace(name, provide(e, a, e.name + "/" + c.label, index, total));
  return out;
}

namespace {

namespace {

// The first field output the spec asks for that a complete case's DONE lists no file of ("" when
// it has them all): a case stored before the spec asked for it is recomputed, not skipped.
std::string missing_field_output(const fs::path& dir, const Experiment& e) {
  if (e.fields.empty()) return "";
  std::vector<std::string> files;
  try {
    const Json done = Json::parse(read_file(dir / "DONE"));
    for (const auto& f : done.at("files")) files.push_back(f.get<std::string>());
  } catch (const std::exception&) {
    return e.fields.front();
  }
  for (const auto& field : e.fields) {
    const std::string ext = field == "exr" ? ".exr" : field == "vdb" ? ".vdb" : ".pvd";
    if (std::none_of(files.begin(), files.end(), [&](const std::string& f) { return f.ends_with(ext); })) return field;
  }
  return "";
}

}  // namespace

CaseResult run_locked_case(const Experiment& e, const Case& c, const SolverRegistry& registry, const RunOptions& options,
                           Progress& progress, int index, int total, ArtifactSupply* artifacts, bool waited) {
  CaseResult result;
  result.dir = case_directory(options, e, c);
  const int repeat = e.repeat_for(options.scale);
  const CaseState state = case_state(result.dir);
  std::string recompute_reason;
  if (state == CaseState::Tampered) recompute_reason = " (recomputed: a file differed from its recorded SHA-256)";
  if (!options.force && state == CaseState::Complete) {
    const int timed = timed_repetitions(result.dir);
    const std::string field = missing_field_output(result.dir, e);
    if (timed >= repeat && field.empty()) {
      result.status = CaseStatus::Skipped;
      result.message = waited ? "completed by another run, skipped" : "complete, skipped";
      return result;
    }
    recompute_reason = !field.empty()
                           ? fmt::format(" (recomputed: the spec asks for field output {}, which it lacked)", field)
                           : fmt::format(" (recomputed: timed {} time(s), the spec asks for {})", timed, repeat);
  }
  const SolverInfo* solver = registry.find(e.solver);
  try {
    std::map<std::string, StoredArtifact> stored;
    if (!c.artifacts.empty()) {
      std::ostringstream quiet_log;
      ArtifactSupply own(registry, options, quiet_log, progress);
      stored = (artifacts ? *artifacts : own).provide(e, c, index, total);
    }
    const fs::path root = spec_root(e.file);
    Json deps = Json::array();
    for (std::size_t i = 0; i < c.dependencies.size(); ++i)
      deps.push_back({{"path", manifest_path(c.dependencies[i], root)}, {"sha256", c.dependency_sha256[i]}});
    Json used = Json::object();
    for (const auto& [name, a] : c.artifacts)
      used[name] = {{"id", a.id}, {"solver", a.solver}, {"dir", (fs::path(kArtifactsDir) / a.id).string()}};
    Json manifest = {
        {"experiment", e.name},
        {"title", e.title},
        {"reproduces", e.reproduces},
        {"family", e.family()},
        {"case", c.label},
        {"case_id", c.id},
        {"spec_file", manifest_path(e.file, root)},
        {"spec_sha256", e.file_sha256},
        {"solver", e.solver},
        {"solver_version", solver->version},
        {"scale", options.scale},
        {"rng_seed", e.rng_seed},
        {"sweep", c.sweep_values},
        {"params", c.params},
        {"input_files", deps},
        {"artifacts", used},
    };
    const Computation comp{*solver, c.params, e.file.parent_path(), e.rng_seed, c.id, repeat, &e, &stored, root};
    const Computed done = compute_into(comp, result.dir, std::move(manifest), options, progress, index, total,
                                       e.name + "/" + c.label);
    result.status = CaseStatus::Computed;
    result.wall_seconds = done.wall_seconds;
    result.message = fmt::format("computed in {:.2f} s", done.wall_seconds) +
                     (repeat > 1 ? fmt::format(" (first of {} identical runs)", repeat) : "") + recompute_reason +
                     (done.completed_elsewhere ? " (another run completed it first)" : "");
    result.warnings = done.warnings;
  } catch (...) {
    result.status = CaseStatus::Failed;
    result.message = failure_message(std::current_exception());
  }
  return result;
}

}  // namespace

void check_store_writable(const fs::path& store) {
  std::error_code ec;
  fs::create_directories(store, ec);
  if (ec) throw SpecError(store, "", "expected a run store directory that can be created (--out), but " + ec.message());
  const fs::path probe = store / fmt::format(".probe-{}-{}", lock_host_name(), ::getpid());
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) {
    const int err = errno;
    throw SpecError(store, "", fmt::format("expected a writable run store directory (--out), but a file cannot be "
                                           "created in it ({})", std::strerror(err)));
  }
  ::close(fd);
  ::unlink(probe.c_str());
}

fs::path case_lock_file(const RunOptions& options, const Experiment& e, const Case& c) {
  return options.out_dir / e.name / (".lock-" + c.id);
}

fs::path artifact_lock_file(const fs::path& store, const std::string& id) {
  return store / kArtifactsDir / (".lock-" + id);
}

std::optional<CaseResult> complete_case(const Experiment& e, const Case& c, const RunOptions& options) {
  CaseResult result;
  result.dir = case_directory(options, e, c);
  if (options.force || case_state(result.dir) != CaseState::Complete) return std::nullopt;
  if (timed_repetitions(result.dir) < e.repeat_for(options.scale)) return std::nullopt;
  if (!missing_field_output(result.dir, e).empty()) return std::nullopt;
  result.status = CaseStatus::Skipped;
  result.message = "complete, skipped";
  return result;
}

CaseResult run_case(const Experiment& e, const Case& c, const SolverRegistry& registry, const RunOptions& options,
                    Progress& progress, int index, int total, ArtifactSupply* artifacts) {
  if (auto done = complete_case(e, c, options)) return *done;
  // One process at a time computes a case; the others wait for it and then find it complete.
  std::ostringstream lock_log;
  fs::create_directories(case_directory(options, e, c).parent_path());
  LockHolder holder;
  const auto lock = StoreLock::acquire(case_lock_file(options, e, c), options.lock, lock_log,
                                       fmt::format("case {}/{}", e.name, c.label), &holder);
  if (!lock) {
    CaseResult busy;
    busy.dir = case_directory(options, e, c);
    busy.status = CaseStatus::Skipped;
    busy.message = fmt::format("being computed by another run ({}), skipped", holder.describe());
    return busy;
  }
  const bool waited = !lock_log.str().empty();
  CaseResult result = run_locked_case(e, c, registry, options, progress, index, total, artifacts, waited);
  std::istringstream lock_lines(lock_log.str());
  for (std::string line; std::getline(lock_lines, line);)
    if (line.rfind("broke ", 0) == 0) result.warnings.push_back(line);
  return result;
}

}  // namespace lumiflow::harness
