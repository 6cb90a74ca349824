// Shared artifacts: a computation that cases depend on (a converged reference image, a fine
// reference simulation, a data table shipped with its citation), computed once per run store
// and reused by every case and every experiment that names it.
//
// An artifact is what a registered solver (its producer) writes for given parameters and a
// seed. A driver declares what a case needs from its parameters as read() left them, at
// validate time, in an `artifacts` member of its parameter struct (make_solver finds it):
//
//   struct MyParams {
//     int ref_spp = 1024;
//     void read(ParamReader& r) { ... }
//     void artifacts(harness::ArtifactNeeds& needs) const {
//       needs.need("reference", "render_image",
//                  {{"scene", needs.case_params().at("scene")}, {"spp", ref_spp}}, needs.rng_seed() + 1);
//     }
//   };
//
// and receives the stored outputs when the case runs: ctx.artifact("reference").image("image").
// The harness validates the producer's parameters with the producer's own reader (relative
// paths resolve against the directory of the spec that names it, as the case's do), so a bad
// artifact is an error before anything runs. The artifact's id hashes everything that
// determines it: the producer's name and version, its parameters, its seed and the content of
// every file it reads. It lives in <store>/_artifacts/<id>/, written as a case is (a staging
// directory renamed into place after its DONE, which lists every file with its SHA-256), and
// the id of every artifact a case uses is part of the case's id and its manifest.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/csv.h"
#include "core/image.h"
#include "core/param_reader.h"

namespace lumiflow::harness {

// One artifact as a driver asks for it.
struct ArtifactRequest {
  std::string name;    // what the case calls it ("reference"): letters, digits, '_' and '-'
  std::string solver;  // the registered solver that computes it
  Json params;         // the producer's parameters (an object)
  std::uint64_t rng_seed = 0;
};

// What a driver's `artifacts(ArtifactNeeds&)` sees and fills at validate time.
class ArtifactNeeds {
 public:
  ArtifactNeeds(const Json& case_params, std::uint64_t rng_seed) : case_params_(case_params), rng_seed_(rng_seed) {}
  // The case's resolved parameters as the spec gives them (paths as written, relative to the
  // spec's directory), for building the producer's parameters from them.
  const Json& case_params() const { return case_params_; }
  // The experiment's base seed of the random number streams (spec key rng_seed).
  std::uint64_t rng_seed() const { return rng_seed_; }
  // Throws std::invalid_argument for a bad or repeated name or parameters that are not an object.
  void need(std::string name, std::string solver, Json params, std::uint64_t rng_seed);
  const std::vector<ArtifactRequest>& requests() const { return requests_; }

 private:
  const Json& case_params_;
  std::uint64_t rng_seed_;
  std::vector<ArtifactRequest> requests_;
};

// An artifact resolved and validated by the harness (spec.cpp).
struct Artifact {
  std::string id;  // 16 hex digits
  std::string solver;
  int solver_version = 1;
  Json params = Json::object();
  std::uint64_t rng_seed = 0;
  std::filesystem::path base_dir;  // where the relative paths of params resolve
  std::vector<std::filesystem::path> dependencies;
  std::vector<std::string> dependency_sha256;
};

// <store>/_artifacts: the artifacts of every experiment of a store. Experiment names cannot
// start with '_', so it never holds an experiment.
inline constexpr const char* kArtifactsDir = "_artifacts";
std::filesystem::path artifact_directory(const std::filesystem::path& store, const std::string& id);

// The outputs of a complete artifact, as a case reads them when it runs. Every accessor
// throws std::runtime_error naming the artifact and what is missing.
class StoredArtifact {
 public:
  StoredArtifact(std::string id, std::string solver, std::filesystem::path dir)
      : id_(std::move(id)), solver_(std::move(solver)), dir_(std::move(dir)) {}
  const std::string& id() const { return id_; }
  const std::string& solver() const { return solver_; }
  const std::filesystem::path& dir() const { return dir_; }

  double metric(const std::string& name) const;
  // The image's exact floats (its PFM); variance(): the variance of the mean its producer
  // wrote beside it, or an empty Image when it wrote none.
  Image image(const std::string& name) const;
  Image variance(const std::string& name) const;
  std::string csv_text(const std::string& name) const;

 private:
  std::filesystem::path file(const std::string& name) const;
  std::string id_, solver_;
  std::filesystem::path dir_;
};

}  // namespace lumiflow::harness
