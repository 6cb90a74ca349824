// Reading scenes: lumiflow's JSON scene format and NRenderer's .scn text format.
//
// JSON (experiments/scenes/render/*.json), every key checked by ParamReader:
//   camera     {position, look_at, up, fov_deg (40), width (500), height (500)}
//   materials  [{name, type: lambertian|phong|blinn_phong|conductor|dielectric, diffuse,
//                specular, exponent, emission, reflect, ior, absorption, tint}]
//   objects    [{type: sphere {center, radius} | triangle {vertices [3], normal?} |
//                parallelogram {corner, u, v, normal?} | mesh {file (OBJ), scale (1)},
//                material, translate ([0,0,0])}]
//   models     [{name, translation, objects [...]}]   (NRenderer's grouping; adds translation)
//   lights     [{type: point {intensity, position} | area {radiance, corner, u, v} |
//                directional {irradiance, direction}}]
// Errors are SceneError "<file>: <JSON pointer>: <what>" (missing material, degenerate
// triangle, NaN, IOR ≤ 0, zero radius, ...).
//
// .scn: NRenderer's line format (framework-facts §1.1). Numbers are read with
// istream >> float exactly as NRenderer does, so "0.05, 0.05" yields (0.05, 0) — the comma
// quirk — unless `nrenderer_comma_quirk` is false (then commas separate numbers). Either
// way each affected line is reported in Scene::warnings.
#pragma once
#include <filesystem>
#include <stdexcept>
#include <string>

#include "core/param_reader.h"
#include "render/scene/scene.h"

namespace lumiflow::render {

class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SceneLoadOptions {
  bool nrenderer_comma_quirk = true;  // .scn: reproduce NRenderer's reading of "0.05,"
};

// The JSON camera object {position, look_at, up, fov_deg, width, height} (also used by the
// euler and sph drivers for their renders); absent keys keep the values `c` holds.
void read_camera(ParamReader r, CameraDesc& c);

// Dispatches on the extension (.json or .scn).
Scene load_scene(const std::filesystem::path& file, const SceneLoadOptions& options = {});
Scene parse_scene_json(const Json& json, const std::filesystem::path& base_dir, const std::string& file_label);
Scene parse_scn(const std::string& text, const std::string& file_label, const SceneLoadOptions& options = {});
// Triangles of an OBJ file (v and f records; polygons fan-triangulated; normals computed).
std::vector<Triangle> load_obj(const std::filesystem::path& file, double scale, const Vec3& translate);

}  // namespace lumiflow::render
