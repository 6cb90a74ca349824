#include "harness/artifact.h"

#include <cctype>
#include <stdexcept>

#include "core/read_file.h"

namespace lumiflow::harness {

namespace fs = std::filesystem;

void ArtifactNeeds::need(std::string name, std::string solver, Json params, std::uint64_t rng_seed) {
  bool ok = !name.empty();
  for (char c : name) ok &= std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  if (!ok) throw std::invalid_argument("artifact name '" + name + "' may use only letters, digits, '_' and '-'");
  for (const auto& r : requests_)
    if (r.name == name) throw std::invalid_argument("artifact '" + name + "' is asked for twice");
  if (!params.is_object()) throw std::invalid_argument("artifact '" + name + "': its parameters must be an object");
  requests_.push_back(ArtifactRequest{std::move(name), std::move(solver), std::move(params), rng_seed});
}

fs::path artifact_directory(const fs::path& store, const std::string& id) { return store / kArtifactsDir / id; }

fs::path StoredArtifact::file(const std::string& name) const {
  const fs::path f = dir_ / name;
  std::error_code ec;
  if (!fs::is_regular_file(f, ec))
    throw std::runtime_error("artifact " + id_ + " (" + solver_ + ") has no " + name + " (in " + dir_.string() + ")");
  return f;
}

double StoredArtifact::metric(const std::string& name) const {
  const Json metrics = Json::parse(read_file(file("metrics.json")));
  const auto it = metrics.find(name);
  if (it == metrics.end() || !it->is_number())
    throw std::runtime_error("artifact " + id_ + " (" + solver_ + ") has no metric '" + name + "'");
  return it->get<double>();
}

Image StoredArtifact::image(const std::string& name) const { return read_pfm(file(name + ".pfm")); }

Image StoredArtifact::variance(const std::string& name) const {
  std::error_code ec;
  if (!fs::is_regular_file(dir_ / (name + ".var.pfm"), ec)) return Image{};
  return read_pfm(file(name + ".var.pfm"));
}

std::string StoredArtifact::csv_text(const std::string& name) const { return read_file(file(name + ".csv")); }

}  // namespace lumiflow::harness
