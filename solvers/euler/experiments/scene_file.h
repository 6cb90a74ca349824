// Loading a smoke scene file (smoke/scene.h) and dispatching on its dimension.
#pragma once
#include <filesystem>
#include <fstream>
#include <string>

#include "euler/smoke/scene.h"

namespace lumiflow::euler {

inline Json load_scene_json(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw ParamError("/scene", "cannot open scene file " + path.string());
  try {
    return Json::parse(in);
  } catch (const std::exception& e) {
    throw ParamError("/scene", "scene file " + path.string() + " is not valid JSON: " + e.what());
  }
}

inline int scene_dimension(const Json& j, const std::filesystem::path& path) {
  ParamReader r(j, "", path.parent_path());
  int dim = 0;
  r.require("dim", dim);
  r.check("dim", dim == 2 || dim == 3, "2 or 3");
  return dim;
}

template <int Dim>
Scene<Dim> read_scene(const Json& j, const std::filesystem::path& path) {
  ParamReader r(j, "", path.parent_path());
  int dim = 0;
  r.require("dim", dim);
  Scene<Dim> s;
  std::string description;  // free text, ignored
  try {
    s.read(r);
    r.get("description", description);
    r.finish();
  } catch (const ParamError& e) {
    throw ParamError("/scene", "in " + path.filename().string() + " at " + e.pointer() + ": " + e.message());
  }
  return s;
}

}  // namespace lumiflow::euler
