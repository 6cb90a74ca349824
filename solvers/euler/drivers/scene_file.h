// Loading a smoke scene file (smoke/scene.h) and dispatching on its dimension.
//
// The file is read with lumiflow::load_json_file (bounded size and nesting; a syntax error
// names the line and column) by a reader that names the file in its errors, so a bad value is
// reported as "<scene file>: <pointer inside it>: <what>", and that shares the experiment
// reader's records: memory estimated for the scene's keys ("size") counts for the case. The
// file itself is a dependency of the case (part of its id) through get_path("scene").
#pragma once
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "core/json_file.h"
#include "euler/smoke/scene.h"

namespace lumiflow::euler {

class SceneFile {
 public:
  // Reads and checks `path` (its "dim", the Scene<dim> keys, a free-text "description").
  // `parent` (the experiment's reader) must outlive this object.
  SceneFile(const std::filesystem::path& path, const ParamReader& parent)
      : json_(std::make_unique<Json>(load_json_file(path))) {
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

 private:
  std::unique_ptr<Json> json_;  // the reader points into it
  std::optional<ParamReader> reader_;
  int dim_ = 0;
  Scene<2> scene2_;
  Scene<3> scene3_;
};

}  // namespace lumiflow::euler
