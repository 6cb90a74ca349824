#include "harness/spec.h"

#include <fmt/format.h>
#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validation_results.hpp>
#include <valijson/validator.hpp>

#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "core/read_file.h"
#include "core/json_file.h"
#include "harness/fields/codecs.h"
#include "harness/fields/exr_file.h"
#include "harness/fields/vdb_file.h"
#include "harness/sha256.h"

namespace lumiflow::harness {

std::string_view embedded_schema(std::string_view name);  // generated (cmake/EmbedFiles.cmake)

namespace fs = std::filesystem;

SpecError::SpecError(const fs::path& file, const std::string& pointer, const std::string& message)
    : std::runtime_error(file.string() + ": " + (pointer.empty() ? "" : pointer + ": ") + message),
      pointer_(pointer) {}

Json parse_json_file(const fs::path& file) {
  try {
    return load_json_file(file);
  } catch (const ParamError& e) {
    throw SpecError(file, e.pointer(), e.message());
  }
}

void check_sizes(const Json& node, const fs::path& file, const std::string& pointer) {
  if (node.is_string()) {
    if (node.get_ref<const std::string&>().size() > kMaxSpecStringLength)
      throw SpecError(file, pointer, fmt::format("expected a string of at most {} characters, got one of {}",
                                                 kMaxSpecStringLength, node.get_ref<const std::string&>().size()));
  } else if (node.is_object()) {
    for (const auto& [key, value] : node.items()) {
      if (key.size() > kMaxSpecStringLength)
        throw SpecError(file, pointer, fmt::format("expected keys of at most {} characters, got one of {}",
                                                   kMaxSpecStringLength, key.size()));
      check_sizes(value, file, pointer + "/" + key);
    }
  } else if (node.is_array()) {
    if (node.size() > kMaxSpecArrayItems)
      throw SpecError(file, pointer, fmt::format("expected an array of at most {} items, got one of {}",
                                                 kMaxSpecArrayItems, node.size()));
    for (std::size_t i = 0; i < node.size(); ++i) check_sizes(node[i], file, pointer + "/" + std::to_string(i));
  }
}

namespace {

// The schema node that describes the document location `parts` (following properties,
// additionalProperties, items and local $refs), or nullptr when the schema says nothing.
const Json* schema_node_at(const Json& root, const std::vector<std::string>& parts) {
  auto resolve = [&](const Json* node) {
    for (int guard = 0; node && node->is_object() && node->contains("$ref") && guard < 8; ++guard) {
      const std::string ref = (*node)["$ref"].get<std::string>();
      if (ref.rfind("#/", 0) != 0) return node;
      node = &root.at(Json::json_pointer(ref.substr(1)));
    }
    return node;
  };
  const Json* node = resolve(&root);
  for (const auto& part : parts) {
    if (!node || !node->is_object()) return nullptr;
    if (node->contains("properties") && (*node)["properties"].contains(part)) node = &(*node)["properties"][part];
    else if (node->contains("additionalProperties") && (*node)["additionalProperties"].is_object())
      node = &(*node)["additionalProperties"];
    else if (node->contains("items") && (*node)["items"].is_object()) node = &(*node)["items"];
    else return nullptr;
    node = resolve(node);
  }
  return node;
}

std::string expected_from_schema(const Json* node) {
  if (!node) return "";
  if (node->contains("enum")) {
    std::string out = "one of ";
    for (std::size_t i = 0; i < (*node)["enum"].size(); ++i) out += (i ? ", " : "") + (*node)["enum"][i].dump();
    return out;
  }
  std::string out;
  if (node->contains("type")) {
    const Json& t = (*node)["type"];
    const std::string type = t.is_string() ? t.get<std::string>() : t.dump();
    out = (type == "object" || type == "array" || type == "integer") ? "an " + type : "a " + type;
  }
  if (node->contains("pattern")) out += " matching " + (*node)["pattern"].get<std::string>();
  if (node->contains("minimum")) out += " >= " + (*node)["minimum"].dump();
  if (node->contains("exclusiveMinimum")) out += " > " + (*node)["exclusiveMinimum"].dump();
  if (node->contains("maximum")) out += " <= " + (*node)["maximum"].dump();
  if (node->contains("minItems")) out += " with at least " + (*node)["minItems"].dump() + " item(s)";
  if (node->contains("description")) out += " (" + (*node)["description"].get<std::string>() + ")";
  return out;
}

// The text between the last pair of single quotes of a valijson message (the key name).
std::string quoted_name(const std::string& message) {
  const auto b = message.rfind('\'');
  const auto a = b == std::string::npos || b == 0 ? std::string::npos : message.rfind('\'', b - 1);
  return a == std::string::npos ? "" : message.substr(a + 1, b - a - 1);
}

}  // namespace

void validate_against_schema(const Json& document, const std::string& schema_name, const fs::path& file) {
  const std::string_view text = embedded_schema(schema_name);
  if (text.empty()) throw std::logic_error("schema not embedded: " + schema_name);
  validate_against_schema(document, Json::parse(text), schema_name, file);
}

void validate_against_schema(const Json& document, const Json& schema_json, const std::string& schema_name,
                             const fs::path& file) {
  valijson::Schema schema;
  valijson::SchemaParser parser;
  valijson::adapters::NlohmannJsonAdapter schema_adapter(schema_json);
  parser.populateSchema(schema_adapter, schema);
  valijson::Validator validator(valijson::Validator::kStrongTypes);
  valijson::ValidationResults results;
  valijson::adapters::NlohmannJsonAdapter doc_adapter(document);
  if (validator.validate(schema, doc_adapter, &results)) return;
  // Report the deepest error: it is the most specific one.
  valijson::ValidationResults::Error error, best;
  bool have = false;
  while (results.popError(error)) {
    if (!have || error.context.size() > best.context.size()) {
      best = error;
      have = true;
    }
  }
  std::vector<std::string> parts;
  for (std::size_t i = 1; i < best.context.size(); ++i) {
    std::string part = best.context[i];
    if (part.size() >= 2 && part.front() == '[' && part.back() == ']') part = part.substr(1, part.size() - 2);
    parts.push_back(part);
  }
  std::string pointer;
  for (const auto& p : parts) pointer += "/" + p;
  const Json* here = schema_node_at(schema_json, parts);
  const std::string& what = best.description;

  if (what.find("could not be validated using 'properties'") != std::string::npos) {
    const std::string key = quoted_name(what);
    std::string allowed;
    if (here && here->contains("properties"))
      for (const auto& [k, v] : (*here)["properties"].items()) allowed += (allowed.empty() ? "" : ", ") + k;
    throw SpecError(file, pointer + "/" + key,
                    "unknown key \"" + key + "\"" +
                        (allowed.empty() ? " (see " + schema_name + ")"
                                         : " (allowed here: " + allowed + "; see " + schema_name + ")"));
  }
  if (what.rfind("Missing required property", 0) == 0)
    throw SpecError(file, pointer + "/" + quoted_name(what), "required key is missing");

  std::string got;
  try {
    got = ", got " + describe_json(document.at(Json::json_pointer(pointer)));
  } catch (const std::exception&) {
  }
  const std::string expected = expected_from_schema(here);
  throw SpecError(file, pointer, (expected.empty() ? what : "expected " + expected) + got);
}

std::string dotted_to_pointer(const std::string& dotted_key) {
  std::string out = "/";
  for (char c : dotted_key) out += (c == '.') ? '/' : c;
  return out;
}

void set_dotted(Json& object, const std::string& dotted_key, const Json& value) {
  Json* node = &object;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = dotted_key.find('.', start);
    const std::string part = dotted_key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (dot == std::string::npos) {
      (*node)[part] = value;
      return;
    }
    Json& next = (*node)[part];
    if (!next.is_object()) next = Json::object();
    node = &next;
    start = dot + 1;
  }
}

Experiment load_experiment(const fs::path& file) {
  Experiment e;
  e.file = file;
  e.raw = parse_json_file(file);
  // Long strings and arrays are refused before the schema sees them: std::regex recurses once
  // per character (a 30,000-character name overflowed the stack), and uniqueItems compares
  // every pair of items (20,000 output names took minutes).
  check_sizes(e.raw, file, "");
  validate_against_schema(e.raw, "experiment.schema.json", file);
  e.file_sha256 = sha256_hex(read_file(file, kMaxJsonFileBytes));
  e.name = e.raw["name"].get<std::string>();
  if (e.name != file.stem().string())
    throw SpecError(file, "/name", fmt::format("expected the file's base name \"{}\", got \"{}\"", file.stem().string(), e.name));
  e.title = e.raw["title"].get<std::string>();
  e.reproduces = e.raw["reproduces"].get<std::string>();
  e.description = e.raw.value("description", "");
  e.solver = e.raw["solver"].get<std::string>();
  e.rng_seed = e.raw.value("rng_seed", std::uint64_t{0});
  if (e.raw.contains("golden")) e.golden = e.raw["golden"];
  const Json& outputs = e.raw["outputs"];
  // Each output name once (here rather than by the schema's uniqueItems, which compares every
  // pair: a spec of 4,096 names took seconds to validate).
  for (const char* kind : {"metrics", "series", "images", "fields", "animations"}) {
    std::map<std::string, std::size_t> seen;
    const Json& names = member_or_empty(outputs, kind);
    for (std::size_t i = 0; names.is_array() && i < names.size(); ++i)
      if (auto [it, fresh] = seen.emplace(names[i].get<std::string>(), i); !fresh)
        throw SpecError(file, fmt::format("/outputs/{}/{}", kind, i),
                        fmt::format("expected each name once, but \"{}\" is also item {}", it->first, it->second));
  }
  e.metrics = outputs.value("metrics", std::vector<std::string>{});
  e.series = outputs.value("series", std::vector<std::string>{});
  e.images = outputs.value("images", std::vector<std::string>{});
  e.fields = outputs.value("fields", std::vector<std::string>{});
  e.animations = outputs.value("animations", std::vector<std::string>{});
  for (std::size_t i = 0; i < e.fields.size(); ++i) {
    const bool built = e.fields[i] == "exr" ? exr_available() : e.fields[i] == "vdb" ? vdb_available() : true;
    if (built) continue;
    // The codecs live in a plugin: a plugin that is missing or broken is named as such, not
    // taken for a build without the library.
    if (std::string why; !field_codecs(&why))
      throw SpecError(file, "/outputs/fields/" + std::to_string(i),
                      fmt::format("\"{}\" needs the field codecs, which cannot be loaded: {}", e.fields[i], why));
    throw SpecError(file, "/outputs/fields/" + std::to_string(i),
                    "this lumiflow was built without " + std::string(e.fields[i] == "exr" ? "OpenEXR (libopenexr-dev)" : "OpenVDB (libopenvdb-dev)") +
                        ": install it (scripts/install-deps.sh) and rebuild");
  }
  for (const auto& [metric, tol] : member_or_empty(e.golden, "metrics").items()) {
    if (std::find(e.metrics.begin(), e.metrics.end(), metric) == e.metrics.end())
      throw SpecError(file, "/golden/metrics/" + metric, "expected a metric listed in /outputs/metrics");
  }
  for (const auto& [image, check] : member_or_empty(e.golden, "images").items()) {
    if (std::find(e.images.begin(), e.images.end(), image) == e.images.end())
      throw SpecError(file, "/golden/images/" + image, "expected an image listed in /outputs/images");
  }
  return e;
}

namespace {

std::string value_label(const Json& v) {
  std::string s = v.is_string() ? v.get<std::string>() : v.dump();
  for (char& c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '+')) c = '-';
  return s;
}

// Maps an error pointer inside the resolved params to the spec location the value came from.
struct OriginMap {
  std::map<std::string, std::string> by_params_pointer;  // params pointer -> spec pointer
  std::string resolve(const std::string& params_pointer) const {
    std::string best_key, best_origin = "/params";
    for (const auto& [key, origin] : by_params_pointer) {
      const bool prefix = params_pointer.compare(0, key.size(), key) == 0 &&
                          (params_pointer.size() == key.size() || params_pointer[key.size()] == '/');
      if (prefix && key.size() >= best_key.size()) {
        best_key = key;
        best_origin = origin;
      }
    }
    if (!best_key.empty()) return best_origin + params_pointer.substr(best_key.size());
    // An error at an object that holds one swept value (a scene override whose path the
    // scene lacks, found above the value) is that sweep entry's.
    const std::string* only = nullptr;
    for (const auto& [key, origin] : by_params_pointer)
      if (key.size() > params_pointer.size() && key.compare(0, params_pointer.size(), params_pointer) == 0 &&
          key[params_pointer.size()] == '/') {
        if (only) return "/params" + params_pointer;
        only = &origin;
      }
    return only ? *only : "/params" + params_pointer;
  }
};

// The artifact `request` of case `label`, validated by its producer's reader (relative paths
// against the spec's directory, memory against the limit) and given its id: the hash of the
// producer and its version, the parameters, the seed and the content of the files it reads.
// `resolved` keeps the ones already validated (every case of a sweep usually asks for one).
Artifact resolve_artifact(const Experiment& e, const std::string& label, const ArtifactRequest& request,
                          const SolverRegistry& registry, const CaseLimits& limits,
                          std::map<std::string, Artifact>& resolved) {
  const fs::path base_dir = e.file.parent_path();
  const std::string key =
      Json{{"solver", request.solver}, {"params", request.params}, {"seed", request.rng_seed}, {"base_dir", base_dir.string()}}
          .dump();
  if (auto it = resolved.find(key); it != resolved.end()) return it->second;
  const std::string what = fmt::format("the artifact '{}' ({}) of case {}", request.name, request.solver, label);
  const SolverInfo* producer = registry.find(request.solver);
  if (!producer) throw SpecError(e.file, "/solver", what + ": its producer is not a registered solver");
  Artifact a;
  a.solver = request.solver;
  a.solver_version = producer->version;
  a.params = request.params;
  a.rng_seed = request.rng_seed;
  a.base_dir = base_dir;
  try {
    ParamReader reader(a.params, "", base_dir);
    reader.set_memory_limit(limits.max_memory_bytes);
    ArtifactNeeds nested(a.params, a.rng_seed);
    producer->validate_case(reader, nested);
    if (!nested.requests().empty())
      throw SpecError(e.file, "/solver", what + ": its producer needs artifacts of its own, which is not supported");
    for (const auto& dep : reader.dependencies())
      if (std::find(a.dependencies.begin(), a.dependencies.end(), dep) == a.dependencies.end())
        a.dependencies.push_back(dep);
  } catch (const ParamError& err) {
    throw SpecError(err.file().empty() ? e.file : err.file(), "", what + ": " + err.pointer() + ": " + err.message());
  }
  for (const auto& dep : a.dependencies) {
    try {
      a.dependency_sha256.push_back(sha256_file(dep));
    } catch (const std::exception& err) {
      throw SpecError(e.file, "/params", std::string(err.what()) + " (an input file of " + what + ")");
    }
  }
  const Json canonical = {{"solver", a.solver}, {"solver_version", a.solver_version}, {"params", a.params},
                          {"seed", a.rng_seed},     {"inputs", a.dependency_sha256}};
  a.id = sha256_hex(canonical.dump()).substr(0, 16);
  resolved.emplace(key, a);
  return a;
}

}  // namespace

int Experiment::repeat_for(const std::string& scale) const {
  const Json& scale_spec = member_or_empty(member_or_empty(raw, "scales"), scale);
  if (scale_spec.contains("repeat")) return scale_spec["repeat"].get<int>();
  return raw.value("repeat", 1);
}

double default_max_memory_bytes() {
  const double pages = static_cast<double>(::sysconf(_SC_PHYS_PAGES));
  const double page_size = static_cast<double>(::sysconf(_SC_PAGE_SIZE));
  return pages > 0 && page_size > 0 ? 0.8 * pages * page_size : 8e9;
}

namespace {

// One axis of the sweep: a parameter path and its list of values, or several paths joined by
// '+' ("solver+stiffness") whose values are zipped: [["wcsph", 1000], ["dfsph", null]].
struct SweepAxis {
  std::string key;
  std::vector<std::string> paths;
  Json values;
  std::string origin;
  SweepAxis() = default;
  SweepAxis(std::string k, Json v, std::string o) : key(std::move(k)), values(std::move(v)), origin(std::move(o)) {
    std::size_t start = 0;
    for (std::size_t plus; (plus = key.find('+', start)) != std::string::npos; start = plus + 1)
      paths.push_back(key.substr(start, plus - start));
    paths.push_back(key.substr(start));
  }
  bool zipped() const { return paths.size() > 1; }
};

// The number of cases of a sweep, or an error naming the axis at which it passes the limit
// (a product of 64 two-value axes must not wrap to 0 cases). A zipped axis ("a+b") needs
// every value to be an array with one entry per parameter path.
template <class Axes>
std::size_t count_cases(const Experiment& e, const Axes& order, const CaseLimits& limits) {
  std::size_t total = 1;
  for (const auto* axis : order) {
    if (!axis->values.is_array() || axis->values.empty())
      throw SpecError(e.file, axis->origin, "expected a non-empty array of values, got " + describe_json(axis->values));
    if (axis->zipped())
      for (std::size_t i = 0; i < axis->values.size(); ++i) {
        const Json& v = axis->values[i];
        if (!v.is_array() || v.size() != axis->paths.size())
          throw SpecError(e.file, axis->origin + "/" + std::to_string(i),
                          fmt::format("expected an array of {} values, one for each of {} (null leaves one unset), got {}",
                                      axis->paths.size(), axis->key, describe_json(v)));
      }
    if (total > limits.max_cases / axis->values.size())
      throw SpecError(e.file, axis->origin,
                      fmt::format("the sweep has more than {} cases with this axis (the limit of one experiment)",
                                  limits.max_cases));
    total *= axis->values.size();
  }
  return total;
}

// Shortens a label that would make error lines and directory listings unreadable: the
// first part stays readable, a hash of the whole keeps it unique.
std::string bounded_label(const std::string& label) {
  constexpr std::size_t kMaxLabel = 120;
  if (label.size() <= kMaxLabel) return label;
  return label.substr(0, kMaxLabel - 17) + "~" + sha256_hex(label).substr(0, 16);
}

}  // namespace

std::vector<Case> expand_cases(const Experiment& e, const std::string& scale, const SolverRegistry& registry,
                               const CaseLimits& limits) {
  if (scale != "quick" && scale != "full") throw SpecError(e.file, "/scales", "unknown scale \"" + scale + "\" (quick or full)");
  const SolverInfo* solver = registry.find(e.solver);
  if (!solver) {
    std::string known;
    for (const auto* s : registry.all()) known += (known.empty() ? "" : ", ") + s->name;
    throw SpecError(e.file, "/solver", "expected a registered solver (" + known + "), got \"" + e.solver + "\"");
  }

  // Base parameters with the scale's overrides.
  Json base = e.raw["params"];
  OriginMap origins;
  const Json scale_spec = member_or_empty(member_or_empty(e.raw, "scales"), scale);
  for (const auto& [key, value] : member_or_empty(scale_spec, "params").items()) {
    set_dotted(base, key, value);
    origins.by_params_pointer[dotted_to_pointer(key)] = "/scales/" + scale + "/params/" + key;
  }

  // Sweep lists, with the scale's replacements; keys in sorted order (nlohmann's object order).
  std::map<std::string, SweepAxis> axes;
  for (const auto& [key, values] : member_or_empty(e.raw, "sweep").items())
    axes[key] = SweepAxis(key, values, "/sweep/" + key);
  for (const auto& [key, values] : member_or_empty(scale_spec, "sweep").items())
    axes[key] = SweepAxis(key, values, "/scales/" + scale + "/sweep/" + key);

  std::vector<const SweepAxis*> order;
  std::map<std::string, std::string> swept_by;  // parameter path -> the axis that sets it
  for (const auto& [key, axis] : axes) {
    order.push_back(&axis);
    for (const auto& path : axis.paths) {
      if (path.empty())
        throw SpecError(e.file, axis.origin, "expected parameter paths joined by '+', got \"" + key + "\"");
      if (auto [it, fresh] = swept_by.emplace(path, key); !fresh)
        throw SpecError(e.file, axis.origin,
                        fmt::format("expected each parameter in one sweep axis, but \"{}\" is in \"{}\" and \"{}\"",
                                    path, it->second, key));
    }
  }
  const std::size_t total = count_cases(e, order, limits);

  std::vector<Case> cases;
  cases.reserve(total);
  std::map<std::string, Artifact> resolved;  // the artifacts validated so far, by their request
  std::map<std::string, Json> labels;  // label -> the sweep values that gave it
  std::vector<std::size_t> index(order.size(), 0);
  for (std::size_t n = 0; n < total; ++n) {
    Case c;
    c.params = base;
    OriginMap case_origins = origins;
    std::string label;
    for (std::size_t a = 0; a < order.size(); ++a) {
      const SweepAxis& axis = *order[a];
      const std::string origin = axis.origin + "/" + std::to_string(index[a]);
      const Json& value = axis.values[index[a]];
      for (std::size_t p = 0; p < axis.paths.size(); ++p) {
        // A zipped axis sets one entry per path; its null entries leave that parameter unset.
        const Json& v = axis.zipped() ? value[p] : value;
        if (axis.zipped() && v.is_null()) continue;
        const std::string& path = axis.paths[p];
        set_dotted(c.params, path, v);
        c.sweep_values[path] = v;
        case_origins.by_params_pointer[dotted_to_pointer(path)] = axis.zipped() ? origin + "/" + std::to_string(p) : origin;
        label += (label.empty() ? "" : "_") + path + "=" + value_label(v);
      }
    }
    c.label = bounded_label(label.empty() ? "default" : label);
    if (auto [it, fresh] = labels.emplace(c.label, c.sweep_values); !fresh)
      throw SpecError(e.file, "/sweep",
                      fmt::format("expected sweep values with distinct case labels, but {} and {} both give \"{}\"",
                                  describe_json(it->second), describe_json(c.sweep_values), c.label));

    // Validate by reading with the solver's own parameter reader; it also estimates the
    // case's memory, which is checked before anything is allocated, and names the shared
    // artifacts the case needs.
    ArtifactNeeds needs(c.params, e.rng_seed);
    try {
      ParamReader reader(c.params, "", e.file.parent_path());
      // A case is refused by the estimate that takes its total over the limit, before the
      // reader goes on to what that estimate was for (ParamReader::estimate_memory).
      reader.set_memory_limit(limits.max_memory_bytes);
      solver->validate_case(reader, needs);
      for (const auto& dep : reader.dependencies())
        if (std::find(c.dependencies.begin(), c.dependencies.end(), dep) == c.dependencies.end())
          c.dependencies.push_back(dep);
    } catch (const ParamError& err) {
      if (!err.file().empty() && err.file() != e.file)
        throw SpecError(err.file(), err.pointer(), err.message() + " (read for " + e.file.string() + ", case " + c.label + ")");
      throw SpecError(e.file, case_origins.resolve(err.pointer()), err.message() + " (case " + c.label + ")");
    } catch (const std::invalid_argument& err) {  // an artifact asked for with a bad name or parameters
      throw SpecError(e.file, "/solver", std::string(err.what()) + " (case " + c.label + ")");
    }
    for (const auto& dep : c.dependencies) {
      try {
        c.dependency_sha256.push_back(sha256_file(dep));
      } catch (const std::exception& err) {
        throw SpecError(e.file, "/params", std::string(err.what()) + " (an input file of case " + c.label + ")");
      }
    }

    Json artifact_ids = Json::object();
    for (const auto& request : needs.requests()) {
      Artifact a = resolve_artifact(e, c.label, request, registry, limits, resolved);
      artifact_ids[request.name] = a.id;
      c.artifacts.emplace(request.name, std::move(a));
    }

    // Case id: hash of the canonical typed configuration and the solver version (and the
    // ids of the artifacts it uses: their results are inputs of the case). The RNG seed is
    // hashed under the name "seed" it had before the spec key became rng_seed, so that the
    // ids of existing run stores stay valid.
    Json canonical = {{"solver", e.solver},        {"solver_version", solver->version},
                      {"params", c.params},        {"seed", e.rng_seed},
                      {"inputs", c.dependency_sha256}};
    if (!artifact_ids.empty()) canonical["artifacts"] = artifact_ids;
    c.id = sha256_hex(canonical.dump()).substr(0, 16);
    cases.push_back(std::move(c));

    // Next index tuple (last axis fastest).
    for (std::size_t a = order.size(); a-- > 0;) {
      if (++index[a] < order[a]->values.size()) break;
      index[a] = 0;
    }
  }
  return cases;
}

}  // namespace lumiflow::harness
