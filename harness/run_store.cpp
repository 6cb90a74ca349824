#include "harness/run_store.h"

#include <fmt/format.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <ctime>

#include "harness/atomic_file.h"
#include "core/blowup.h"
#include "core/parallel.h"
#include "harness/sha256.h"
#include "harness/build_info.h"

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

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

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
    const pid_t pid = leftover_owner(entry.path().filename().string());
    // Only this machine's processes can be asked; a process that is gone left it behind.
    if (pid > 0 && pid != ::getpid() && ::kill(pid, 0) != 0 && errno == ESRCH) stale.push_back(entry.path());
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

std::vector<std::string> missing_outputs(const Experiment& e, const CaseOutputs& out) {
  std::vector<std::string> missing;
  for (const auto& m : e.metrics)
    if (!out.metrics().count(m)) missing.push_back("metric " + m);
  for (const auto& s : e.series)
    if (!out.all_series().count(s)) missing.push_back("series " + s);
  for (const auto& i : e.images)
    if (!out.images().count(i)) missing.push_back("image " + i);
  return missing;
}

// Writes every output into `dir` and returns the file names (DONE not included).
std::vector<std::string> write_outputs(const fs::path& dir, const CaseOutputs& out) {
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
  put("timings.json", Json(out.timings()).dump(2) + "\n");
  for (const auto& [name, s] : out.all_series()) put(name + ".csv", s.to_csv());
  for (const auto& [name, entry] : out.images()) {
    for (float v : entry.image.values())
      if (!std::isfinite(v)) throw std::runtime_error("image '" + name + "' has a non-finite pixel");
    put(name + ".pfm", encode_pfm(entry.image));
    put(name + ".png", encode_png(display_transform(entry.image, entry.display)));
    if (!entry.variance.empty()) put(name + ".var.pfm", encode_pfm(entry.variance));
  }
  return files;
}

}  // namespace

CaseResult run_case(const Experiment& e, const Case& c, const SolverRegistry& registry, const RunOptions& options,
                    Progress& progress, int index, int total) {
  CaseResult result;
  result.dir = case_directory(options, e, c);
  const CaseState state = case_state(result.dir);
  if (!options.force && state == CaseState::Complete) {
    result.status = CaseStatus::Skipped;
    result.message = "complete, skipped";
    return result;
  }
  std::string recompute_reason;
  if (state == CaseState::Tampered) recompute_reason = " (recomputed: a file differed from its recorded SHA-256)";
  const SolverInfo* solver = registry.find(e.solver);
  const fs::path experiment_dir = result.dir.parent_path();
  fs::create_directories(experiment_dir);
  const fs::path staging = experiment_dir / fmt::format(".staging-{}-{}", c.id, ::getpid());
  std::error_code ec;
  fs::remove_all(staging, ec);
  fs::create_directories(staging);

  const int threads = options.threads > 0 ? options.threads : static_cast<int>(::sysconf(_SC_NPROCESSORS_ONLN));
  CaseOutputs outputs;
  const std::string started = utc_now();
  const auto wall0 = std::chrono::steady_clock::now();
  const double cpu0 = process_cpu_seconds();
  progress.start_case(index, total, e.name + "/" + c.label);
  try {
    ThreadScope scope(threads);
    CaseContext ctx{threads, e.seed, options.scale, e.file.parent_path(), outputs, progress};
    ParamReader reader(c.params, "", e.file.parent_path());
    solver->run(reader, ctx);
    progress.end_case();
    result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    const double cpu = process_cpu_seconds() - cpu0;
    if (auto missing = missing_outputs(e, outputs); !missing.empty()) {
      std::string list;
      for (const auto& m : missing) list += (list.empty() ? "" : ", ") + m;
      throw std::runtime_error("the solver did not produce the declared outputs: " + list);
    }
    std::vector<std::string> files = write_outputs(staging, outputs);

    Json images = Json::object();
    for (const auto& [name, entry] : outputs.images())
      images[name] = {{"width", entry.image.width()}, {"height", entry.image.height()},
                      {"channels", entry.image.channels()}, {"display", display_name(entry.display)},
                      {"has_variance", !entry.variance.empty()}};
    Json deps = Json::array();
    for (std::size_t i = 0; i < c.dependencies.size(); ++i)
      deps.push_back({{"path", c.dependencies[i].string()}, {"sha256", c.dependency_sha256[i]}});
    Json manifest = {
        {"experiment", e.name},
        {"title", e.title},
        {"reproduces", e.reproduces},
        {"family", e.family()},
        {"case", c.label},
        {"case_id", c.id},
        {"spec_file", e.file.lexically_normal().string()},
        {"spec_sha256", e.file_sha256},
        {"solver", e.solver},
        {"solver_version", solver->version},
        {"scale", options.scale},
        {"seed", e.seed},
        {"sweep", c.sweep_values},
        {"params", c.params},
        {"input_files", deps},
        {"threads", threads},
        {"started_utc", started},
        {"wall_seconds", result.wall_seconds},
        {"cpu_seconds", cpu},
        {"images", images},
        {"warnings", outputs.warnings()},
        {"build", provenance_json()},
    };
    write_file_atomic(staging / "manifest.json", manifest.dump(2) + "\n");
    files.push_back("manifest.json");
    // DONE, written last, lists every file with its SHA-256, so a result edited afterwards
    // is noticed (and recomputed) instead of being taken as complete.
    Json sha = Json::object();
    for (const auto& f : files) sha[f] = sha256_file(staging / f);
    write_file_atomic(staging / "DONE", Json{{"case_id", c.id}, {"files", files}, {"sha256", sha}}.dump() + "\n");

    // Swap the finished case into place; an older complete case is removed only afterwards.
    const fs::path old = experiment_dir / fmt::format(".old-{}-{}", c.id, ::getpid());
    if (fs::exists(result.dir)) fs::rename(result.dir, old, ec);
    fs::rename(staging, result.dir, ec);
    result.status = CaseStatus::Computed;
    result.message = fmt::format("computed in {:.2f} s", result.wall_seconds) + recompute_reason;
    result.warnings = outputs.warnings();
    if (ec) {
      // Another run (e.g. a parallel ctest) finished the same case first: same id, same
      // bits, so its complete case stands and this copy is dropped.
      if (!case_is_complete(result.dir)) throw fs::filesystem_error("cannot move the case into place", staging, result.dir, ec);
      fs::remove_all(staging, ec);
      result.message += " (another run completed it first)";
    }
    fs::remove_all(old, ec);
  } catch (const BlowUpError& err) {
    progress.end_case();
    fs::remove_all(staging, ec);
    result.status = CaseStatus::Failed;
    result.message = err.what();
  } catch (const std::bad_alloc&) {
    progress.end_case();
    fs::remove_all(staging, ec);
    result.status = CaseStatus::Failed;
    result.message = "out of memory while computing the case: an allocation its memory estimate did not foresee, "
                     "or other processes hold the memory (lower the parameters that size it)";
  } catch (const std::exception& err) {
    progress.end_case();
    fs::remove_all(staging, ec);
    result.status = CaseStatus::Failed;
    result.message = err.what();
  }
  return result;
}

}  // namespace lumiflow::harness
