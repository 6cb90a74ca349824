// Loading a smoke scene file (smoke/scene.h) and dispatching on its dimension.
//
// The file is read with lumiflow::load_json_file (bounded size and nesting; a syntax error
// names the line and column) by a reader that names the file in its errors, so a bad value is
// reported as "<scene file>: <pointer inside it>: <what>", and that shares the experiment
// reader's records: memory estimated for the scene's keys ("size") counts for the case. The
// file itself is a dependency of the case (part of its id) through get_path("scene").
//
// `scene_overrides` replaces values of the file before it is read (core/json_overrides.h), so
// that a sweep can vary one (scene_overrides.sources.0.temperature); the overrides are case
// parameters (in the case id), and the scene as used is a case output (used_scene).
#pragma once
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "core/json_file.h"
#include "core/json_overrides.h"
#include "euler/smoke/scene.h"
#include "harness/solver.h"

namespace lumiflow::euler {

inline constexpr ParamDoc kSceneOverrideDocs[] = {
    {"scene_overrides", "", "values of the scene file replaced, mirroring it: {\"sources\": {\"0\": {\"temperature\": 2}}} "
                            "(array items by index or \"name\"); sweep one as scene_overrides.sources.0.temperature"},
};

// The spec's overrides of the scene file (an empty object when absent), read before finish().
inline Json read_scene_overrides(ParamReader& r) {
  r.document(kSceneOverrideDocs);
  return read_json_overrides(r, "scene_overrides");
}

class SceneFile {
 public:
  // Reads and checks `path` (its "dim", the Scene<dim> keys, a free-text "description") with
  // `overrides` (read_scene_overrides) applied. `parent` (the experiment's reader) must
  // outlive this object.
  SceneFile(const std::filesystem::path& path, const Json& overrides, const ParamReader& parent)
      : json_(std::make_unique<Json>()) {
    OverriddenJson loaded = load_json_with_overrides(path, overrides, parent.pointer_of("scene_overrides"));
    *json_ = std::move(loaded.document);
    used_ = {path, *json_, std::move(loaded.overridden)};
    reader_.emplace(*json_, "", path.parent_path(), path);
    reader_->share_records_with(parent);
    ParamReader& r = *reader_;
    r.require("dim", dim_);
    r.check("dim", dim_ == 2 || dim_ == 3, "2 or 3");
    std::string description;  // free text, ignored
    r.get("description", description);
    if (dim_ == 2) scene2_.read(r);
    else scene3_.read(r);
    r.finish();
  }
  SceneFile(const SceneFile&) = delete;
  SceneFile& operator=(const SceneFile&) = delete;

  int dim() const { return dim_; }
  const Scene<2>& scene2() const { return scene2_; }
  const Scene<3>& scene3() const { return scene3_; }
  // The file's reader: checks and memory estimates of its keys name the scene file.
  const ParamReader& reader() const { return *reader_; }
  // The scene as the case uses it, for the case's outputs (CaseOutputs::scene).
  const harness::UsedScene& used_scene() const { return used_; }

 private:
  std::unique_ptr<Json> json_;  // the reader points into it
  harness::UsedScene used_;
  std::optional<ParamReader> reader_;
  int dim_ = 0;
  Scene<2> scene2_;
  Scene<3> scene3_;
};

}  // namespace lumiflow::euler
