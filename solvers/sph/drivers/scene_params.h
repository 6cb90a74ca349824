// Reading a WCSPH configuration from an experiment: the scene file (key `scene`, a JSON
// object of WcsphParams keys under experiments/scenes/sph/) first, then any WcsphParams key
// given beside it in the experiment's params, which overrides the scene's value.
//
// The scene file is read by its own reader (lumiflow::load_json_file: bounded size and
// nesting, syntax errors with line and column), which names the file in its errors, so a bad
// value in it is reported as "<scene file>: <pointer inside it>: <what>". Its records are the
// experiment reader's: the scene is a dependency of the case (part of its id) and the memory
// estimated for keys it sets counts for the case.
//
// Two keys of the scene belong to the drivers, not to WcsphParams: `dam_height` gives a dam
// break's column a height other than 2 dam_a (the column is then passed to the solver as a
// box and one block, the box and block resolve_geometry builds for a × 2a), and
// `h_over_spacing` makes the support radius follow the spacing (studies that sweep it).
//
// `scene_overrides` replaces values of the scene file before it is read (core/json_overrides.h),
// so that a sweep can vary a value inside the file (scene_overrides.blocks.0.hi); the overrides
// are case parameters (in the case id), and the scene as used is a case output (used_scene).
#pragma once
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "core/json_file.h"
#include "core/json_overrides.h"
#include "core/parallel.h"
#include "core/param_reader.h"
#include "harness/solver.h"
#include "sph/scene/dam_column.h"
#include "sph/wcsph/wcsph_params.h"

namespace lumiflow::sph {

// A number for messages: 6 significant digits.
inline std::string short_number(double x) { return fmt::format("{:.6g}", x); }

inline constexpr ParamDoc kSceneKeyDocs[] = {
    {"scene", "", "a scene file (experiments/scenes/sph/*.json) of WcsphParams keys; the experiment's keys override it"},
    {"dam_height", "m", "dam break: the column's height (Martin & Moyce's n² a; absent: 2 dam_a); the width is dam_a"},
    {"h_over_spacing", "", "> 0: the support radius h is this many spacings (replaces h); 0: h as given"},
    {"scene_overrides", "", "values of the scene file replaced before it is read, mirroring it: {\"dam_height\": 0.8} or "
                            "{\"blocks\": {\"0\": {\"hi\": [0.5, 1.0]}}} (array items by index or \"name\"); sweep one as "
                            "scene_overrides.dam_height"},
};

// The driver keys of a scene (kSceneKeyDocs), read from the scene file and then the experiment.
struct SceneDriverKeys {
  double dam_height = 0.0;  // 0: absent
  double h_over_spacing = 0.0;
  void read_fields(ParamReader& r) {
    r.get("dam_height", dam_height).get("h_over_spacing", h_over_spacing);
  }
};

class SceneAndOverrides {
 public:
  // Reads the scene (checked on its own, so that its errors name the scene file), then the
  // overrides of `r`, and checks the combination. `r` must outlive this object.
  explicit SceneAndOverrides(ParamReader& r) : keys_(r) {
    r.document(kSceneKeyDocs);
    std::filesystem::path scene;
    r.get_path("scene", scene);
    const Json overrides = read_json_overrides(r, "scene_overrides");
    r.check("scene_overrides", overrides.empty() || !scene.empty(), "a scene file (key scene) to override");
    if (!scene.empty()) {
      OverriddenJson loaded = load_json_with_overrides(scene, overrides, r.pointer_of("scene_overrides"));
      scene_json_ = std::make_unique<Json>(std::move(loaded.document));
      used_scene_ = harness::UsedScene{scene, *scene_json_, std::move(loaded.overridden)};
      scene_reader_.emplace(*scene_json_, "", scene.parent_path(), scene);
      scene_reader_->share_records_with(r);
      params_.read_fields(*scene_reader_);
      driver_keys_.read_fields(*scene_reader_);
      scene_reader_->finish();
      if (driver_keys_.h_over_spacing > 0) params_.h = driver_keys_.h_over_spacing * params_.spacing;
      params_.validate(*scene_reader_);
      keys_ = KeySources(r, &*scene_reader_);
    }
    params_.read_fields(r);
    driver_keys_.read_fields(r);
    apply_h_over_spacing(r);
    params_.validate(keys_);
    apply_dam_height(r);
  }
  SceneAndOverrides(const SceneAndOverrides&) = delete;
  SceneAndOverrides& operator=(const SceneAndOverrides&) = delete;

  const WcsphParams& params() const { return params_; }
  // The dam break's column (inactive without one), for the front and column metrics.
  const DamColumn& dam() const { return dam_; }
  // The reader of each key (the experiment's, or the scene file's when only it sets the key).
  const KeySources& keys() const { return keys_; }
  // The scene file as the case uses it (after scene_overrides; none without a scene), for the
  // case's outputs (CaseOutputs::scene).
  const std::optional<harness::UsedScene>& used_scene() const { return used_scene_; }

 private:
  bool set_anywhere(const ParamReader& r, const std::string& key) const {
    return r.has(key) || (scene_reader_ && scene_reader_->has(key)) || r.documenting();
  }

  void apply_h_over_spacing(const ParamReader& r) {
    if (!set_anywhere(r, "h_over_spacing")) return;
    const double k = driver_keys_.h_over_spacing;
    keys_.check("h_over_spacing", k == 0 || (k >= 1 && k <= kMaxSupportRatio),
                "0 (h as given) or a support radius of 1 to " + short_number(kMaxSupportRatio) + " spacings");
    if (k > 0) params_.h = k * params_.spacing;
  }

  // A column of width dam_a and height dam_height: the box and the column resolve_geometry
  // builds, with the height replaced (the column spans the tank's depth in 3D).
  void apply_dam_height(const ParamReader& r) {
    if (params_.dam_a > 0) dam_ = {params_.dam_a, 2.0 * params_.dam_a};
    if (!set_anywhere(r, "dam_height")) return;
    const double height = driver_keys_.dam_height;
    keys_.check("dam_a", params_.dam_a > 0, "a positive column width when dam_height is set");
    keys_.check("dam_height", height > 0 && std::isfinite(height), "a positive column height in m");
    keys_.check("dam_height", height >= 2 * params_.spacing * (1 - 1e-12), "a column at least two particles high");
    keys_.check("dam_height", height <= params_.tank_height * (1 + 1e-12),
                "a column no higher than the tank (tank_height)");
    if (r.documenting()) return;
    WcsphParams q = resolve_geometry(params_);
    q.blocks[0].hi[1] = height;
    q.dam_a = 0.0;
    params_ = std::move(q);
    dam_ = {dam_.width, height};
    params_.validate(keys_);
  }

  WcsphParams params_;
  SceneDriverKeys driver_keys_;
  DamColumn dam_;
  std::unique_ptr<Json> scene_json_;  // the scene reader points into it
  std::optional<ParamReader> scene_reader_;
  std::optional<harness::UsedScene> used_scene_;
  KeySources keys_;
};

inline WcsphParams read_scene_and_overrides(ParamReader& r) { return SceneAndOverrides(r).params(); }

// Writes the scene a case read (SceneAndOverrides::used_scene) as its scene.json.
inline void write_used_scene(const std::optional<harness::UsedScene>& used, harness::CaseOutputs& out) {
  if (used) out.scene("scene", *used);
}

// Longest list of times (frames, report times, time steps to try) a driver takes: each entry
// is an image or a metric of the case.
inline constexpr std::size_t kMaxTimes = 10000;

// The fewest steps a run of t_end takes with time step dt (the CFL rule can only make the
// steps shorter than cfl h / c0, the bound at rest). Checked against kMaxSteps before the
// step count is formed, so that it never overflows and t += dt always advances; the error
// names `dt_key` (or the pressure key when the CFL bound is what makes the steps short).
inline void check_step_count(const KeySources& keys, const WcsphParams& p, double dt, const std::string& dt_key,
                             double t_end) {
  const double c0 = std::sqrt(p.gamma * p.pressure_b() / p.rho0);
  const double cfl_dt = p.cfl * p.h / c0;
  const bool cfl_bound = p.time_step == TimeStepRule::Cfl && cfl_dt < dt;
  const double step = cfl_bound ? cfl_dt : dt;
  const double steps = t_end / step;
  if (steps <= kMaxSteps) return;
  if (cfl_bound) {
    const std::string key = p.pressure_scale == PressureScale::Stiffness ? "stiffness" : "sound_speed";
    keys.check(key, false,
               "a speed of sound whose CFL step cfl h / c0 = " + short_number(cfl_dt) + " s covers t_end " +
                   short_number(t_end) + " s in at most " + short_number(kMaxSteps) + " steps (it would take " +
                   short_number(steps) + ")");
  }
  keys.check(dt_key, false,
             "a time step of at least t_end / " + short_number(kMaxSteps) + " = " + short_number(t_end / kMaxSteps) +
                 " s (t_end " + short_number(t_end) + " s at " + short_number(dt) + " s would take " +
                 short_number(steps) + " steps)");
}

// Records the solver's memory under the keys that drive it (count_particles, wcsph_footprint):
// the fluid particles under "spacing", the wall particles under "walls", the neighbour grid
// under "h".
inline void estimate_solver_memory(const SceneAndOverrides& in) {
  const WcsphParams& p = in.params();
  const WcsphCounts n = count_particles(p);
  const WcsphFootprint f = wcsph_footprint(p.dim, n, max_threads());
  in.keys().estimate_memory("spacing", f.fluid_bytes,
                            "for the fluid particles and their neighbour lists (" + short_number(n.fluid) +
                                " particles at spacing " + short_number(p.spacing) + " m, " +
                                short_number(n.neighbours) + " neighbours each)");
  if (f.wall_bytes > 0)
    in.keys().estimate_memory("walls", f.wall_bytes,
                              "for the wall particles (" + short_number(n.walls) + " at spacing " +
                                  short_number(p.spacing) + " m)");
  in.keys().estimate_memory("h", f.grid_bytes,
                            "for the neighbour grid (" + short_number(n.grid_cells) + " cells of h = " +
                                short_number(p.h) + " m over the container)");
}

}  // namespace lumiflow::sph
