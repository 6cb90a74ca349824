// Values of a JSON document (a scene file) replaced from a spec, so that a sweep can vary a
// value of the scene without a copy of the file per value.
//
// The overrides mirror the document: {"materials": {"Glass": {"ior": 1.2}}} replaces the
// "ior" of the material named "Glass". Inside an array, a key is either an index
// ("sources": {"0": {"temperature": 2}}) or the "name" of one of its objects. Only values
// the document has can be replaced, by a value of the same JSON type (any number for a
// number): a misspelt path or a string where the document has a number is an error that names
// the override, never a silently ignored key. A spec sweeps one with a dotted key:
// "scene_overrides.materials.Glass.ior": [1.2, 1.5, 2.0].
//
// Every family reads its scene files' overrides the same way: read_json_overrides for the
// spec's key, load_json_with_overrides for the file.
#pragma once
#include <filesystem>
#include <string>

#include "core/param_reader.h"

namespace lumiflow {

// Applies `overrides` (an object) to `document`. Throws ParamError at the override's pointer
// (`overrides_pointer` + its path inside the overrides), naming `document_label` and what the
// document has there. Returns the values replaced, as an object from each one's JSON pointer
// into the document (array items by index, also where the override names one by "name") to
// its new value.
Json apply_json_overrides(Json& document, const Json& overrides, const std::string& overrides_pointer,
                          const std::string& document_label);

// The overrides under `key` of `r`: an empty object when absent. The caller documents the key.
Json read_json_overrides(ParamReader& r, const std::string& key);

// A JSON document as a case uses it: the file read with load_json_file (bounded size and
// nesting), then `overrides` applied, errors naming `overrides_pointer` and "the scene <file>".
struct OverriddenJson {
  Json document;
  Json overridden = Json::object();  // what apply_json_overrides returned
};
OverriddenJson load_json_with_overrides(const std::filesystem::path& file, const Json& overrides,
                                        const std::string& overrides_pointer);

// How the overrides' errors name a scene file.
inline std::string scene_label(const std::filesystem::path& file) { return "the scene " + file.string(); }

}  // namespace lumiflow
