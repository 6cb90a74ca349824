// Helpers shared by the render solver drivers: scene loading (at validate time, to check it
// and estimate it; at run time with the chosen acceleration), memory estimates, image
// statistics (wall-clock timing: core/stopwatch.h).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <thread>

#include "core/image.h"
#include "core/json_file.h"
#include "core/json_overrides.h"
#include "core/stopwatch.h"
#include "harness/solver.h"
#include "render/integrators/render.h"
#include "render/scene/scene_io.h"

namespace lumiflow::render {

// The scene named by parameter `key`, read in a driver's read(). The harness calls read()
// to validate a case before anything runs, so a scene or mesh that cannot be used fails
// there, named with its file and JSON pointer or line; its OBJ files become dependencies of
// the case (hashed into its id, listed in input_files) and its primitives' memory is
// estimated. The harness calls read() again to run the case, and the run renders the scene
// read then (take_prepared), so each run reads its files once.
//
// `<key>_overrides` replaces values of a .json scene before it is parsed (core/json_overrides.h),
// so that a sweep can vary one (scene_overrides.materials.Glass.ior); the overrides are case
// parameters, so they are in the case id and the manifest. Given `used`, read_scene also keeps
// a .json scene as the case uses it (after the overrides), for the case's scene.json
// (CaseOutputs::scene); a .scn scene has no JSON to keep and leaves it empty.
inline constexpr ParamDoc kSceneOverrideDocs[] = {
    {"scene_overrides", "", "values of the .json scene replaced, mirroring the file: {\"materials\": {\"Glass\": {\"ior\": 1.2}}} (array items by index or \"name\"); sweep one as scene_overrides.materials.Glass.ior"},
    {"point_scene_overrides", "", "values of point_scene replaced, as scene_overrides"},
    {"path_scene_overrides", "", "values of path_scene replaced, as scene_overrides"},
};

// The overrides of scene key `key`, read before the driver's finish() (which rejects unknown keys).
inline Json read_scene_overrides(ParamReader& r, const std::string& key) {
  const std::string overrides_key = key + "_overrides";
  for (std::size_t i = 0; i < std::size(kSceneOverrideDocs); ++i)
    if (kSceneOverrideDocs[i].key == overrides_key) r.document(std::span(kSceneOverrideDocs).subspan(i, 1));
  return read_json_overrides(r, overrides_key);
}

inline std::shared_ptr<Scene> read_scene(ParamReader& r, const std::string& key, const std::filesystem::path& file,
                                         const Json& overrides, bool comma_quirk = true,
                                         std::optional<harness::UsedScene>* used = nullptr) {
  const std::string overrides_key = key + "_overrides";
  if (r.documenting()) return std::make_shared<Scene>();  // no file: the keys' defaults only
  if (!overrides.empty() && file.extension() != ".json")
    throw ParamError(r.pointer_of(overrides_key), "expected a .json scene to override (" + file.string() +
                                                      " is not one: convert it, or give the values in a .json scene)");
  SceneLoadOptions o;
  o.nrenderer_comma_quirk = comma_quirk;
  o.records = &r;  // the JSON reader estimates what it reads, against the scene file's keys
  try {
    std::shared_ptr<Scene> scene;
    if (overrides.empty() && !(used && file.extension() == ".json")) {
      scene = std::make_shared<Scene>(load_scene(file, o));
    } else {
      Json document;
      try {
        document = load_json_file(file);  // bounded in size and nesting
      } catch (const ParamError& e) {
        throw SceneError(file.string(), e.pointer(), e.message());
      }
      Json overridden = apply_json_overrides(document, overrides, r.pointer_of(overrides_key), scene_label(file));
      scene = std::make_shared<Scene>(parse_scene_json(document, file.parent_path(), file.string(), o));
      if (used) *used = harness::UsedScene{file, std::move(document), std::move(overridden)};
    }
    if (file.extension() == ".scn") {
      double bytes = 0;
      for (const Primitive& p : scene->primitives) bytes += peak_bytes_per_primitive(p.kind);
      r.estimate_memory(key, bytes, "the scene's primitives and their BVH");
    }
    return scene;
  } catch (const SceneError& e) {
    throw e.as_param_error();
  }
}

// The scene of read_scene for rendering (moved out: a case runs once), prepared with the
// settings' acceleration; what its readers noticed (the .scn comma quirk, triangles dropped,
// a scene without light) goes to the case's warnings, and its number of light sources
// (Scene::light_sources: lights, the environment, emissive primitives) to metric `lights`.
inline Scene take_prepared(const std::shared_ptr<Scene>& loaded, const RenderSettings& s, harness::CaseOutputs& out) {
  Scene scene = std::move(*loaded);
  for (const std::string& w : scene.warnings) out.warning(w);
  out.metric("lights", static_cast<double>(scene.light_sources()));
  scene.prepare(s.accel, s.bvh_min_primitives);
  return scene;
}

// A render whose wall-clock time goes to the case's timing `timing` (timings are never
// results, so the render itself is exactly render()'s).
inline RenderOutput timed_render(const Scene& scene, const RenderSettings& s, std::uint64_t seed,
                                 harness::CaseOutputs& out, const std::string& timing) {
  const Stopwatch watch;
  RenderOutput r = render(scene, s, seed);
  out.timing(timing, watch.seconds());
  return r;
}

// Writes a render's mean as image `name` (NRenderer's display), with its variance where the
// case has one to give.
inline void write_render(harness::CaseOutputs& out, const std::string& name, RenderOutput&& r, bool with_variance) {
  if (with_variance)
    out.image_with_variance(name, std::move(r.mean), std::move(r.variance_of_mean), harness::Display::Sqrt);
  else
    out.image(name, std::move(r.mean), harness::Display::Sqrt);
}

// The seed of a converged reference render: its streams independent of the image's, so
// that the error against it is not correlated noise.
inline std::uint64_t reference_seed(std::uint64_t seed) { return seed + 0x9e3779b9ULL; }

// A converged reference is a shared artifact (harness/artifact.h): render_image's outputs for
// `params` (its keys: render_image.cpp), rendered once per run store with the reference seed
// and compared against by every case and experiment that asks for the same one.
// `overrides_key`: the case's key of the scene's overrides, if any, which the reference
// renders with (as render_image's scene_overrides).
inline void need_reference(harness::ArtifactNeeds& needs, Json params, const std::string& overrides_key = "scene_overrides") {
  params.erase("scene_overrides");
  if (const Json& c = needs.case_params(); c.contains(overrides_key) && !c.at(overrides_key).empty())
    params["scene_overrides"] = c.at(overrides_key);
  needs.need("reference", "render_image", std::move(params), reference_seed(needs.rng_seed()));
}

// The reference as render_image stored it: the mean's exact floats, the variance of the mean
// (0 where it wrote none: one sample per pixel) and the ray counts.
inline RenderOutput stored_reference(const harness::CaseContext& ctx) {
  const harness::StoredArtifact& a = ctx.artifact("reference");
  RenderOutput r;
  r.mean = a.image("image");
  r.variance_of_mean = a.variance("image");
  if (r.variance_of_mean.empty()) r.variance_of_mean = Image(r.mean.width(), r.mean.height(), r.mean.channels(), 0.0f);
  r.rays.primary = static_cast<std::int64_t>(a.metric("rays_primary"));
  r.rays.shadow = static_cast<std::int64_t>(a.metric("rays_shadow"));
  r.rays.secondary = static_cast<std::int64_t>(a.metric("rays_secondary"));
  return r;
}

// Images of the rendered size alive at a case's peak: `images` of 3 float channels (a
// render keeps its mean and its variance; the harness then writes each output image as PFM
// text and PNG, about 1.5 images more: measured 667 MB peak RSS for one 4000² render with
// variance, 3.5 images of 192 MB). Attributed to width, or to the scene when its camera
// gives the size.
inline void estimate_images(const ParamReader& r, const RenderSettings& s, const Scene& scene, double images) {
  const double pixels = static_cast<double>(s.width_for(scene)) * static_cast<double>(s.height_for(scene));
  r.estimate_memory(s.width > 0 ? "width" : "scene", images * pixels * 3.0 * sizeof(float),
                    "the image buffers (mean and variance of each render, the output files)");
}
inline constexpr double kImagesWrittenAtOnce = 1.5;

// Whitted's recursion frames past the inline ones, on every thread at once.
inline void estimate_whitted_stack(const ParamReader& r, const RenderSettings& s) {
  if (s.integrator != IntegratorKind::Whitted) return;
  const double threads = std::max(1u, std::thread::hardware_concurrency());
  r.estimate_memory("max_depth", threads * static_cast<double>(whitted_stack_bytes(s.whitted.max_depth)),
                    "Whitted's recursion frames");
}

inline double image_mean(const Image& im) {
  double m = 0;
  for (float v : im.values()) m += v;
  return im.empty() ? 0.0 : m / static_cast<double>(im.size());
}

// Root mean square difference over all channels.
inline double rmse(const Image& a, const Image& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double d = double(a.data()[i]) - double(b.data()[i]);
    s += d * d;
  }
  return std::sqrt(s / static_cast<double>(a.size()));
}

// Fraction of pixels that are black (all channels 0) in `im` but not in `ref`.
inline double new_black_fraction(const Image& im, const Image& ref) {
  std::size_t n = 0;
  for (int y = 0; y < im.height(); ++y)
    for (int x = 0; x < im.width(); ++x) {
      bool black = true, ref_black = true;
      for (int c = 0; c < im.channels(); ++c) {
        black &= im.at(x, y, c) == 0.0f;
        ref_black &= ref.at(x, y, c) == 0.0f;
      }
      n += black && !ref_black;
    }
  return static_cast<double>(n) / (static_cast<double>(im.width()) * im.height());
}

inline void ray_metrics(harness::CaseOutputs& out, const RayCounts& r, const std::string& prefix = "") {
  out.metric(prefix + "rays_primary", static_cast<double>(r.primary));
  out.metric(prefix + "rays_shadow", static_cast<double>(r.shadow));
  out.metric(prefix + "rays_secondary", static_cast<double>(r.secondary));
  out.metric(prefix + "rays_total", static_cast<double>(r.total()));
}

}  // namespace lumiflow::render
