// Reading a WCSPH configuration from an experiment: the scene file (key `scene`, a JSON
// object of WcsphParams keys under experiments/scenes/sph/) first, then any WcsphParams key
// given beside it in the experiment's params, which overrides the scene's value.
#pragma once
#include <filesystem>
#include <fstream>

#include "core/param_reader.h"
#include "sph/wcsph/wcsph_params.h"

namespace lumiflow::sph {

inline WcsphParams read_scene_and_overrides(ParamReader& r) {
  WcsphParams sim;
  std::filesystem::path scene;
  r.get_path("scene", scene);
  if (!scene.empty()) {
    std::ifstream in(scene);
    Json j;
    try {
      j = Json::parse(in);
    } catch (const std::exception& e) {
      throw ParamError(r.pointer_of("scene"), "scene file " + scene.string() + " is not valid JSON: " + e.what());
    }
    ParamReader sr(j, scene.filename().string() + ":", scene.parent_path());
    sim.read_fields(sr);
    sr.finish();
    sim.validate(sr);
  }
  sim.read_fields(r);
  sim.validate(r);
  return sim;
}

}  // namespace lumiflow::sph
