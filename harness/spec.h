// Declarative experiments: loading, schema validation, sweep expansion and case ids.
//
// A spec file (experiments/<family>/<name>.json, format in experiments/schema/) names a
// solver and its parameters, a sweep whose product gives the cases, and per-scale
// overrides. Loading checks the envelope against the JSON Schema; expanding resolves each
// case's parameters (params <- scale overrides <- sweep values) and reads them with the
// solver's own reader, so every bad value is reported, with the file and the JSON path it
// came from, before anything runs.
#pragma once
#include <cstdint>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/param_reader.h"
#include "harness/solver.h"

namespace lumiflow::harness {

// A bad spec: "<file>: <json pointer>: <what was expected>".
class SpecError : public std::runtime_error {
 public:
  SpecError(const std::filesystem::path& file, const std::string& pointer, const std::string& message);
  const std::string& pointer() const { return pointer_; }

 private:
  std::string pointer_;
};

struct Experiment {
  std::filesystem::path file;
  std::string file_sha256;
  Json raw;
  std::string name, title, reproduces, description, solver;
  std::uint64_t rng_seed = 0;  // spec key rng_seed: the base of every random number stream
  Json golden = Json::object();
  std::vector<std::string> metrics, series, images;  // declared outputs
  std::vector<std::string> fields;                   // field outputs asked for: "exr", "vdb", "vtk"
  std::vector<std::string> animations;               // animation outputs asked for (videos <name>.mp4)
  std::string family() const { return file.parent_path().filename().string(); }
  // Timed repetitions of each case at a scale: scales.<scale>.repeat, else repeat, else 1.
  int repeat_for(const std::string& scale) const;
};

struct Case {
  std::string label;  // "default", or the sweep values: "q=0.1_variant=seed"
  Json sweep_values = Json::object();
  Json params = Json::object();  // resolved parameters
  std::vector<std::filesystem::path> dependencies;
  std::vector<std::string> dependency_sha256;
  std::map<std::string, Artifact> artifacts;  // the shared artifacts it needs, by the names its driver gave them
  std::string id;  // 16 hex digits
};

// Throws SpecError. Checks the JSON syntax, the schema, and that "name" matches the file.
Experiment load_experiment(const std::filesystem::path& file);

// What one experiment may ask for. A case whose parameters' memory estimate exceeds
// max_memory_bytes is refused before it runs, as is a sweep of more than max_cases cases.
double default_max_memory_bytes();  // 80 % of the machine's physical memory
struct CaseLimits {
  double max_memory_bytes = default_max_memory_bytes();
  std::size_t max_cases = 100000;
};

// The cases at a scale ("quick" or "full"), each validated by the solver's reader (which
// also estimates its memory: see ParamReader::estimate_memory), with the artifacts each
// needs validated by their producers' readers (artifact.h). Labels are unique: two
// sweep values that would give one label are an error. Throws SpecError naming the spec
// path a bad value came from (or the scene file, for a value read from one).
std::vector<Case> expand_cases(const Experiment& experiment, const std::string& scale,
                               const SolverRegistry& registry, const CaseLimits& limits = CaseLimits{});

// Validates a JSON document against one of the embedded schemas ("experiment.schema.json",
// "golden.schema.json"); throws SpecError with the first violations.
void validate_against_schema(const Json& document, const std::string& schema_name,
                             const std::filesystem::path& file);
// The same against a schema given as a document (e.g. experiments/scenes/render/scene.schema.json).
void validate_against_schema(const Json& document, const Json& schema, const std::string& schema_name,
                             const std::filesystem::path& file);

// Parses a JSON file (bounded in size and nesting, see core/json_file.h); throws SpecError
// with the line and column of a syntax error.
Json parse_json_file(const std::filesystem::path& file);

// Strings and keys of a spec are at most this long (names, labels, descriptions, paths), and
// its arrays (sweep values, output names) at most this many items.
inline constexpr std::size_t kMaxSpecStringLength = 4096;
inline constexpr std::size_t kMaxSpecArrayItems = 4096;
// The most timed repetitions of a case a spec may ask for.
inline constexpr int kMaxRepeat = 1000;
// Throws SpecError at the first string or key of `node` longer than kMaxSpecStringLength, or
// array longer than kMaxSpecArrayItems.
void check_sizes(const Json& node, const std::filesystem::path& file, const std::string& pointer = "");

// Sets a dotted key ("roulette.q") inside an object, creating intermediate objects.
void set_dotted(Json& object, const std::string& dotted_key, const Json& value);
std::string dotted_to_pointer(const std::string& dotted_key);

}  // namespace lumiflow::harness
