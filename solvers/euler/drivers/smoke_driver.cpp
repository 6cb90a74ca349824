// Solver "euler_smoke": runs a smoke scene (smoke/smoke_solver.h) and records what the seed's
// Fig. 4 / Fig. 5 show, plus the numbers behind them.
//
// Parameters: kSmokeDriverDocs below and every SmokeParams key (smoke/smoke_solver.h) with its
// default; `lumiflow list --solvers --params` gives their types, defaults and bounds. The 3D
// camera, absent, sees the whole grid box from azimuth 35° (from −x towards −y), 20° above the
// horizontal, up (0, 0, 1), fov 40°, 256×256, in the grid's coordinates (cell c spans
// [c·h, (c+1)·h], z up).
//
// Outputs: series `steps` (step, time, mass, kinetic_energy, max_div_before, max_div_after,
// mean_div_removed, iterations, relative_residual, and in a scene with solids the period-2
// stripe measure of smoke/stripes.h: stripe_density, stripe_u, stripe_v[, stripe_w], the
// Nyquist share in x of each field in the layer under the first solid box, and its largest
// value over the run as metrics max_stripe_density, max_stripe_u, ...); metrics per frame f: mass_f,
// kinetic_energy_f, max_div_f, iterations_f; summary metrics; images density_f (2D, RGB,
// solids green as the framework's renderer) or slice_x_f, slice_y_f, volume_f (3D; the cube
// green and Lambert-shaded, the grid box's edges grey), and a
// one-channel raw density_final / slice_final for per-pixel goldens; animation `motion` (spec
// outputs.animations, with animation_frames > 0: density_f's view in 2D, volume_f's in 3D, or
// slice_x_f's without volume_render, at evenly spaced steps from the first to the last).
// Timings: seconds per phase, per step, and per thread count.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "core/dispatch_dim.h"
#include "core/parallel.h"
#include "core/stopwatch.h"
#include "euler/drivers/euler_solvers.h"
#include "euler/drivers/grid_output.h"
#include "euler/drivers/scene_file.h"
#include "view/volume_render.h"
#include "euler/smoke/smoke_solver.h"
#include "euler/smoke/stripes.h"
#include "harness/video/animation_params.h"
#include "view/camera_json.h"

namespace lumiflow::euler {

using namespace lumiflow::view;  // the renders of solvers/view
namespace {

constexpr ParamDoc kSmokeDriverDocs[] = {
    {"scene", "", "the scene file, experiments/scenes/euler/*.json (smoke/scene.h)"},
    {"steps", "", "time steps"},
    {"frames", "", "steps (1..steps) at which images and frame metrics are written; the last step always is"},
    {"thread_counts", "", "if given (e.g. [1, 2]): the whole run repeated with each thread count; metric "
                          "identical_bits says whether all gave the same bits"},
    {"volume_render", "", "3D: also write volume_f, an emission–absorption ray march of the density"},
    {"camera", "", "3D: the volume render's camera, as in the render scenes (view/camera_json.h); absent keys "
                   "keep the default, the whole grid box from azimuth 35° and 20° above, fov 40°, 256×256"},
};

struct SmokeDriverParams {
  std::filesystem::path scene;
  int dim = 2;
  Scene<2> scene2;  // the scene of the file's dimension
  Scene<3> scene3;
  harness::UsedScene used_scene;  // the file as read, for the case's scene.json
  int steps = 200;
  std::vector<int> frames;
  std::vector<int> thread_counts;
  bool volume_render = true;
  VolumeRenderParams volume;  // 3D only
  harness::AnimationParams animation;  // the video `motion`
  SmokeParams smoke;

  void read(ParamReader& r) {
    r.document(kSmokeDriverDocs);
    r.require_path("scene", scene);
    const Json overrides = read_scene_overrides(r);
    std::optional<SceneFile> file;  // none when documenting: the keys' defaults only
    if (!r.documenting()) {
      file.emplace(scene, overrides, r);
      used_scene = file->used_scene();
      dim = file->dim();
      scene2 = file->scene2();
      scene3 = file->scene3();
    }
    if (dim == 3) volume.camera = default_volume_camera(scene3.size, scene3.cell_size);
    r.get_in("steps", steps, 1, kMaxSteps).get("frames", frames).get("thread_counts", thread_counts);
    r.get("volume_render", volume_render);
    r.check("frames", frames.size() <= kMaxFrames, "at most " + std::to_string(kMaxFrames) + " frames");
    for (int f : frames) r.check("frames", f >= 1 && f <= steps, "steps between 1 and `steps`");
    r.check("thread_counts", thread_counts.size() <= 16, "at most 16 thread counts (each repeats the whole run)");
    for (int t : thread_counts) r.check("thread_counts", t >= 1 && t <= 64, "thread counts from 1 to 64");
    if (r.has("camera") || r.documenting()) view::read_camera(r.child("camera"), volume.camera);
    animation.read(r);
    r.check("animation_frames", animation.frames <= steps, "at most one frame per step (animation_frames <= steps)");
    smoke.read(r);
    r.finish();
    if (!file) return;
    dispatch_dim(dim, [&]<int Dim>() { check_sources<Dim>(file->reader()); });
    // Each frame once, in order, and the last step always.
    if (std::find(frames.begin(), frames.end(), steps) == frames.end()) frames.push_back(steps);
    std::sort(frames.begin(), frames.end());
    frames.erase(std::unique(frames.begin(), frames.end()), frames.end());
    dispatch_dim(dim, [&]<int Dim>() { estimate_memory<Dim>(file->reader(), r); });
  }

  template <int Dim>
  const Scene<Dim>& scene_of() const {
    if constexpr (Dim == 2) return scene2;
    else return scene3;
  }

  // A source face faster than max_speed would be a blow-up before the first step did anything:
  // it is the scene's value that is wrong.
  template <int Dim>
  void check_sources(const ParamReader& scene_reader) const {
    const Scene<Dim>& sc = scene_of<Dim>();
    for (std::size_t i = 0; i < sc.sources.size(); ++i)
      for (int a = 0; a < Dim; ++a)
        if (!(std::abs(sc.sources[i].velocity[a]) <= smoke.max_speed))
          throw scene_reader.fail(scene_reader.pointer_of("sources") + "/" + std::to_string(i) + "/velocity",
                                  fmt::format("expected velocity components of at most max_speed ({:.6g}), got {:.6g}",
                                              smoke.max_speed, sc.sources[i].velocity[a]));
  }

  // The solver and the final fields each run keeps (under the scene's "size"), the images of
  // the frames (float RGB, kept until the case ends) and the per-step series rows (a std::vector
  // of 9 doubles each, 10 + Dim with the stripe measure).
  template <int Dim>
  void estimate_memory(const ParamReader& scene_reader, const ParamReader& r) const {
    const Scene<Dim>& sc = scene_of<Dim>();
    double cells = 1, faces = 0;
    for (int a = 0; a < Dim; ++a) cells *= sc.size[a];
    for (int a = 0; a < Dim; ++a) faces += cells / sc.size[a] * (sc.size[a] + 1.0);
    std::string grid;
    for (int a = 0; a < Dim; ++a) grid += (a ? " × " : "") + std::to_string(sc.size[a]);
    const double final_fields = 8 * (cells + faces);
    scene_reader.estimate_memory("size", SmokeSolver<Dim>::estimated_bytes(sc, smoke) + final_fields,
                                 "for the " + grid + " grid and its " + smoke.projection.poisson.solver + " pressure solver");
    if (!thread_counts.empty()) r.estimate_memory("thread_counts", final_fields, "for the repeated runs' final fields");
    double frame_pixels = cells, final_pixels = cells;  // 2D: one pixel per cell
    if constexpr (Dim == 3) {
      frame_pixels = (double(sc.size[1]) + sc.size[0]) * sc.size[2] +
                     (volume_render ? double(volume.camera.width) * volume.camera.height : 0.0);
      final_pixels = double(sc.size[1]) * sc.size[2];
    }
    r.estimate_memory("frames", 12 * frame_pixels * static_cast<double>(frames.size()) + 4 * final_pixels,
                      "for the images of " + std::to_string(frames.size()) + " frames");
    r.estimate_memory("steps", (40.0 + (9 + 1 + Dim) * 8) * steps, "for the per-step series");
    animation.estimate_memory(r, Dim == 2 ? cells
                                 : volume_render ? double(volume.camera.width) * volume.camera.height
                                                 : double(sc.size[1]) * sc.size[2]);
  }
};

float clamp01(double v) { return static_cast<float>(std::clamp(v, 0.0, 1.0)); }

// 2D: the framework's drawModel 0 at one pixel per cell: grey density, solids green.
Image density_image_2d(const MacGrid<2>& g, int channels) {
  Image im(g.n[0], g.n[1], channels);
  for (int j = 0; j < g.n[1]; ++j)
    for (int i = 0; i < g.n[0]; ++i) {
      const int row = g.n[1] - 1 - j;
      const bool solid = g.solid_cell({i, j});
      const double d = g.density({i, j});
      if (channels == 1) {
        im.at(i, row) = static_cast<float>(d);  // raw values (solid cells hold no smoke)
      } else {
        for (int c = 0; c < 3; ++c) im.at(i, row, c) = solid ? (c == 1 ? 1.0f : 0.0f) : clamp01(d);
      }
    }
  return im;
}

// 3D slice through cell index `at` of `axis` (0: the y–z plane, 1: the x–z plane); z up.
Image slice_image_3d(const MacGrid<3>& g, int axis, int at, int channels) {
  const int w = axis == 0 ? g.n[1] : g.n[0];
  Image im(w, g.n[2], channels);
  for (int k = 0; k < g.n[2]; ++k)
    for (int u = 0; u < w; ++u) {
      const IVec<3> c = axis == 0 ? IVec<3>{at, u, k} : IVec<3>{u, at, k};
      const bool solid = g.solid_cell(c);
      const double d = g.density(c);
      const int row = g.n[2] - 1 - k;
      if (channels == 1) {
        im.at(u, row) = static_cast<float>(d);
      } else {
        for (int ch = 0; ch < 3; ++ch) im.at(u, row, ch) = solid ? (ch == 1 ? 1.0f : 0.0f) : clamp01(d);
      }
    }
  return im;
}

// An animation frame (spec outputs.animations): the view of the still frames, the volume
// render in 3D (the x-slice without volume_render).
template <int Dim>
Image animation_image(const MacGrid<Dim>& g, const SmokeDriverParams& p) {
  if constexpr (Dim == 2) {
    (void)p;
    return density_image_2d(g, 3);
  } else {
    return p.volume_render ? volume_image(g, p.volume) : slice_image_3d(g, 0, g.n[0] / 2, 3);
  }
}

// What animation_image shows, for the video's caption.
std::string animation_view(int dim, bool volume_render) {
  if (dim == 2) return "the smoke density in grey, solids green (the still frames' view, each cell a square of pixels)";
  return volume_render ? "the volume render of the smoke density through the camera (the still frames' view)"
                       : "the smoke density in the x-midplane slice, solids green";
}

template <int Dim>
struct RunResult {
  std::vector<double> final_density;
  std::vector<double> final_velocity;
  std::array<double, kPhaseCount> phase_seconds{};
  double total_seconds = 0.0;
};

template <int Dim>
RunResult<Dim> simulate(const SmokeDriverParams& p, const Scene<Dim>& scene, harness::CaseContext& ctx, bool record) {
  SmokeSolver<Dim> solver(scene, p.smoke);
  std::vector<std::string> columns = {"step", "time", "mass", "kinetic_energy", "max_div_before", "max_div_after",
                                      "mean_div_removed", "iterations", "relative_residual"};
  // The period-2 stripe measure (smoke/stripes.h), in scenes with solids.
  const bool stripes = !scene.solids.empty();
  const SampleBox<Dim> layer = stripe_layer(scene);
  static const char* const axis_names[3] = {"u", "v", "w"};
  std::vector<std::string> stripe_names = {"density"};
  for (int a = 0; a < Dim; ++a) stripe_names.push_back(axis_names[a]);
  std::vector<double> max_stripe(stripe_names.size(), 0.0);
  if (stripes)
    for (const std::string& n : stripe_names) columns.push_back("stripe_" + n);
  Series series(columns);
  double sum_it = 0, worst_res = 0, worst_div = 0;
  int max_it = 0;
  std::size_t next_frame = 0;
  const std::vector<int> animation_steps =
      record && ctx.wants_animation("motion") ? p.animation.steps(p.steps) : std::vector<int>{};
  const harness::AnimationStyle animation_style{p.animation.fps, animation_view(Dim, p.volume_render)};
  std::size_t next_animation = 0;
  const Stopwatch run_time;
  for (int s = 1; s <= p.steps; ++s) {
    const StepStats st = solver.step();
    const ProjectionStats& pr = st.projection;
    const MacGrid<Dim>& g = solver.grid();
    sum_it += pr.poisson.iterations;
    max_it = std::max(max_it, pr.poisson.iterations);
    worst_res = std::max(worst_res, pr.poisson.relative_residual);
    worst_div = std::max(worst_div, pr.max_divergence_after);
    if (record) {
      std::vector<double> row = {double(s), s * p.smoke.dt, g.smoke_mass(), g.kinetic_energy(), pr.max_divergence_before,
                                 pr.max_divergence_after, pr.mean_divergence, double(pr.poisson.iterations),
                                 pr.poisson.relative_residual};
      if (stripes) {
        const StripeEnergy<Dim> e = stripe_energy(g, layer);
        for (std::size_t k = 0; k < stripe_names.size(); ++k) {
          const double v = k == 0 ? e.density : e.velocity[k - 1];
          row.push_back(v);
          max_stripe[k] = std::max(max_stripe[k], v);
        }
      }
      series.add_row(std::move(row));
      if (next_frame < p.frames.size() && p.frames[next_frame] == s) {
        const std::string f = std::to_string(s);
        ctx.out.metric("mass_" + f, g.smoke_mass());
        ctx.out.metric("kinetic_energy_" + f, g.kinetic_energy());
        if constexpr (Dim == 3)
          if (ctx.wants("vdb")) ctx.out.grid("smoke", grid_frame(g, s * p.smoke.dt));  // OpenVDB field output
        ctx.out.metric("max_div_" + f, pr.max_divergence_after);
        ctx.out.metric("iterations_" + f, pr.poisson.iterations);
        if constexpr (Dim == 2) {
          ctx.out.image("density_" + f, density_image_2d(g, 3));
        } else {
          ctx.out.image("slice_x_" + f, slice_image_3d(g, 0, g.n[0] / 2, 3));
          ctx.out.image("slice_y_" + f, slice_image_3d(g, 1, g.n[1] / 2, 3));
          if (p.volume_render) ctx.out.image("volume_" + f, volume_image(g, p.volume));
        }
        ++next_frame;
      }
      // The video's frame of this step, drawn as the still frames are.
      if (next_animation < animation_steps.size() && animation_steps[next_animation] == s) {
        ctx.out.animation_frame("motion", animation_image(g, p), s * p.smoke.dt, animation_style);
        ++next_animation;
      }
      ctx.progress.steps(s, p.steps);
    }
  }
  RunResult<Dim> out;
  out.total_seconds = run_time.seconds();
  out.phase_seconds = solver.phase_seconds();
  const MacGrid<Dim>& g = solver.grid();
  out.final_density = g.density.data;
  for (int a = 0; a < Dim; ++a) out.final_velocity.insert(out.final_velocity.end(), g.vel[a].data.begin(), g.vel[a].data.end());
  if (record) {
    ctx.out.series("steps", std::move(series));
    ctx.out.metric("mean_iterations", sum_it / p.steps);
    ctx.out.metric("max_iterations", max_it);
    ctx.out.metric("worst_relative_residual", worst_res);
    ctx.out.metric("worst_max_div", worst_div);
    ctx.out.metric("final_mass", g.smoke_mass());
    ctx.out.metric("final_kinetic_energy", g.kinetic_energy());
    if (stripes)
      for (std::size_t k = 0; k < stripe_names.size(); ++k) ctx.out.metric("max_stripe_" + stripe_names[k], max_stripe[k]);
    if constexpr (Dim == 2) {
      ctx.out.image("density_final", density_image_2d(g, 1));
    } else {
      ctx.out.image("slice_final", slice_image_3d(g, 0, g.n[0] / 2, 1));
    }
  }
  return out;
}

template <int Dim>
void run_dim(const SmokeDriverParams& p, harness::CaseContext& ctx) {
  const Scene<Dim>& scene = p.scene_of<Dim>();
  auto timings = [&](const RunResult<Dim>& r, const std::string& prefix) {
    for (int ph = 0; ph < kPhaseCount; ++ph)
      ctx.out.timing(prefix + "phase_" + phase_name(ph) + "_seconds_per_step", r.phase_seconds[static_cast<std::size_t>(ph)] / p.steps);
    ctx.out.timing(prefix + "step_seconds", r.total_seconds / p.steps);
  };
  const RunResult<Dim> main = simulate<Dim>(p, scene, ctx, true);
  timings(main, "");
  if (!p.thread_counts.empty()) {
    bool same = true;
    for (int t : p.thread_counts) {
      ThreadScope scope(t);
      const RunResult<Dim> r = simulate<Dim>(p, scene, ctx, false);
      timings(r, "threads_" + std::to_string(t) + "_");
      same = same && r.final_density == main.final_density && r.final_velocity == main.final_velocity;
    }
    ctx.out.metric("identical_bits", same ? 1.0 : 0.0);
  }
}

void run_smoke(const SmokeDriverParams& p, harness::CaseContext& ctx) {
  ctx.out.scene("scene", p.used_scene);
  dispatch_dim(p.dim, [&]<int Dim>() { run_dim<Dim>(p, ctx); });
}

}  // namespace

harness::SolverInfo smoke_solver_info() {
  return harness::make_solver<SmokeDriverParams>(
      "euler_smoke", "euler", 4,
      "Grid smoke (MAC grid, semi-Lagrangian advection, Boussinesq buoyancy, projection) on a 2D or 3D scene",
      run_smoke);
}

}  // namespace lumiflow::euler
