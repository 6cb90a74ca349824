#include "core/json_overrides.h"

#include <charconv>
#include <optional>

#include "core/json_file.h"

namespace lumiflow {
namespace {

std::string escape_pointer(const std::string& key) {
  std::string out;
  for (char c : key) out += c == '~' ? "~0" : c == '/' ? "~1" : std::string(1, c);
  return out;
}

// The index of the element of `array` a key names: an index, or the object whose "name" is
// the key; nullopt when there is none.
std::optional<std::size_t> array_index(const Json& array, const std::string& key) {
  std::size_t index = 0;
  const auto [end, ec] = std::from_chars(key.data(), key.data() + key.size(), index);
  if (ec == std::errc() && end == key.data() + key.size())
    return index < array.size() ? std::optional<std::size_t>(index) : std::nullopt;
  for (std::size_t i = 0; i < array.size(); ++i)
    if (array[i].is_object() && array[i].contains("name") && array[i]["name"] == key) return i;
  return std::nullopt;
}

bool same_kind(const Json& a, const Json& b) {
  return (a.is_number() && b.is_number()) || a.type() == b.type();
}

// `target_path` is the path as the overrides spell it (for messages), `resolved_path` the
// JSON pointer into the document (array items by index).
void apply(Json& target, const Json& overrides, const std::string& pointer, const std::string& target_path,
           const std::string& resolved_path, const std::string& label, Json& replaced) {
  if (!overrides.is_object())
    throw ParamError(pointer, "expected an object mirroring " + label + ", got " + describe_json(overrides));
  for (const auto& [key, value] : overrides.items()) {
    const std::string at = pointer + "/" + escape_pointer(key);
    const std::string path = target_path + "/" + escape_pointer(key);
    Json* slot = nullptr;
    std::string resolved = resolved_path + "/" + escape_pointer(key);
    if (target.is_object() && target.contains(key)) {
      slot = &target[key];
    } else if (target.is_array()) {
      if (const auto index = array_index(target, key)) {
        slot = &target[*index];
        resolved = resolved_path + "/" + std::to_string(*index);
      }
    }
    if (!slot)
      throw ParamError(at, label + " has no value at " + path +
                               (target.is_array() ? " (an array: name an index or the \"name\" of one of its objects)" : ""));
    // An object in the overrides descends (into an object, or an array by index or name);
    // anything else replaces the value, which must keep its JSON type.
    if (value.is_object() && (slot->is_object() || slot->is_array())) {
      apply(*slot, value, at, path, resolved, label, replaced);
      continue;
    }
    if (!same_kind(*slot, value))
      throw ParamError(at, "expected a value like " + describe_json(*slot) + " (what " + label + " has at " + path +
                               "), got " + describe_json(value));
    *slot = value;
    replaced[resolved] = value;
  }
}

}  // namespace

Json apply_json_overrides(Json& document, const Json& overrides, const std::string& overrides_pointer,
                          const std::string& document_label) {
  Json replaced = Json::object();
  apply(document, overrides, overrides_pointer, "", "", document_label, replaced);
  return replaced;
}

Json read_json_overrides(ParamReader& r, const std::string& key) {
  Json overrides = Json::object();
  r.get(key, overrides);
  return overrides;
}

OverriddenJson load_json_with_overrides(const std::filesystem::path& file, const Json& overrides,
                                        const std::string& overrides_pointer) {
  OverriddenJson out;
  out.document = load_json_file(file);
  out.overridden = apply_json_overrides(out.document, overrides, overrides_pointer, scene_label(file));
  return out;
}

}  // namespace lumiflow
