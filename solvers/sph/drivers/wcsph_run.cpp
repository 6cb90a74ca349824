// Solvers "wcsph_run" and "sph_run": run one SPH scene (2D or 3D) for a simulated time and
// record its evolution. wcsph_run runs WCSPH (the block2d, kernels, restitution, dambreak2d and
// twoblocks3d experiments); sph_run runs the pressure solver named by its key `solver`
// (sph_solvers experiment) and records the solver's accuracy and iterations too.
//
// Parameters: kRunDocs below, the scene and every WcsphParams key (wcsph/wcsph_params.h), and
// for sph_run the key `solver` and the PressureSolveParams keys (pressure/pressure_solve_params.h);
// `lumiflow list --solvers --params` gives their types, defaults and bounds. The 3D camera,
// absent, sees the container from azimuth 45° (from +x, −y for z up) and 30° above, fov 40°,
// image_size².
// Limits: at most kMaxTimes entries per list, at most kMaxSteps time steps (t_end / dt, or
// t_end / (cfl h / c0) with the CFL rule) and samples (t_end / sample_every).
//
// Outputs: images frame<k> (the side view of frames.h) and, in 3D, render<k> (the shaded
// render); animation `motion` (spec outputs.animations, with animation_frames > 0: the
// frames' view, the shaded render in 3D, evenly spaced over [0, t_end]);
// series `energy` (t, kinetic, density_error, density_max, min_pair, max_height);
// metrics particles, ke_max, energy_gain (ke_max ÷ (initial kinetic + potential energy above
// the floor); > 1: the scheme created energy), ke_final, time_to_rest, density_error_final, density_max,
// min_pair_distance (÷ spacing), wall_clamps (particle-steps clamped at a wall), splash_height (highest particle after the first impact,
// above the floor, m); dam break (dam_a > 0): series `front` (T, Z) with Z = x_front/a,
// T = t √(2g/a), and `column` (T, H) with H = column height at the left wall / (2a),
// metrics front_Z_T<k>, residual_height. The column is a × n²a (dam_a × dam_height, default
// n² = 2) and T = n t √(g/a), H = h/(n²a) (Martin & Moyce 1952). With `reference_front` (a
// measured front, front_reference.h; experiments/data/martin_moyce_1952_*.csv): metrics error
// (the RMS of ΔZ over the table points the run covers), front_error_points, front_T_end.
// With `hydrostatic_average` > 0 (a tank at rest), over that last stretch of the run: metrics
// density_deviation_mean (percent: the mean over its steps of the mean compression
// mean_i max(ρ_i/ρ0 − 1, 0)), density_deviation_max (percent: the largest ρ_i/ρ0 − 1),
// pressure_error (the RMS over the interior particles, h from the walls and floor and below
// the surface band y < H − h, of p̄_i − ρ0 g (H − y_i), p̄ the pressure averaged over the stretch, ÷ ρ0 g H;
// H = M / (ρ0 A) the height of the fluid at rest density over the box's floor A, y above the
// floor; hydrostatic_probe.h), and error = density_deviation_mean. Timings: seconds per phase and per step.
// sph_run also: metrics steps, dt_mean, density_error_mean and density_error_max (percent: the
// mean and the largest over the steps of the mean compression mean_i max(ρ_i/ρ0 − 1, 0) of
// each step's density pass), iterations_mean (pressure-solver iterations per step: DFSPH's
// density + divergence solves, IISPH's solve, 0 for WCSPH), density_iterations_mean,
// divergence_iterations_mean, unconverged_solves (solves stopped by their cap; the first is
// also a warning with its step and phase); timing seconds_per_simulated_second.
// Limits (incompressible solvers): at most kMaxSteps steps at dt_min (CFL) or dt (fixed).
#include <algorithm>
#include <cmath>

#include "core/dispatch_dim.h"
#include "core/parallel.h"
#include "view/camera_json.h"
#include "sph/drivers/frames.h"
#include "harness/video/animation_params.h"
#include "sph/drivers/particle_output.h"
#include "sph/drivers/front_reference.h"
#include "sph/drivers/hydrostatic_probe.h"
#include "view/particle_render.h"
#include "sph/drivers/scene_params.h"
#include "sph/drivers/sph_solvers.h"
#include "sph/fluid/pressure_solvers.h"
#include "sph/wcsph/wcsph.h"

namespace lumiflow::sph {

using namespace lumiflow::view;  // the renders of solvers/view
namespace {

constexpr ParamDoc kRunDocs[] = {
    {"t_end", "s", "simulated time"},
    {"sample_every", "s", "interval of the series' samples"},
    {"frames", "s", "times (ascending) of the frames written as images frame0, frame1, ..."},
    {"image_size", "px", "the longest side of a frame"},
    {"render", "", "3D: also write render0, render1, ... at the frame times: the particles as Lambert-shaded "
                   "spheres through a pinhole camera (view/particle_render.h)"},
    {"sphere_radius", "spacings", "3D: the rendered spheres' radius"},
    {"camera", "", "3D: the render's camera, as in the render scenes (view/camera_json.h); absent keys keep the "
                   "default view of the container"},
    {"rest_speed", "m/s", "time_to_rest: the first time after the kinetic-energy peak at which the rms speed stays "
                          "below this until the end"},
    {"report_times", "s", "times (ascending) of the metrics ke_t<k>, density_error_t<k>"},
    {"front_T", "", "dam break only: dimensionless times (ascending) of the metrics front_Z_T<k>"},
    {"reference_front", "", "dam break only: a measured front (CSV of T,Z, experiments/data/); metric error = RMS ΔZ "
                            "over its points the run covers"},
    {"hydrostatic_average", "s", "> 0: a tank at rest; the last stretch of the run over which the density deviation "
                                 "and the pressure against ρ0 g (H − y) are measured (metric error)"},
};
constexpr ParamDoc kSolverChoiceDocs[] = {
    {"solver", "", "the pressure solver: wcsph (Becker & Teschner 2007), dfsph (Bender & Koschier 2015), iisph "
                   "(Ihmsen et al. 2014)"},
};

struct WcsphRunParams {
  WcsphParams sim;
  double t_end = 2.0;
  double sample_every = 0.01;
  std::vector<double> frames;
  int image_size = 200;
  double rest_speed = 0.02;
  std::vector<double> report_times;
  std::vector<double> front_T{1.0, 2.0, 3.0};
  DamColumn dam;  // from the scene (SceneAndOverrides::dam)
  std::optional<harness::UsedScene> used_scene;  // the scene file as read, for the case's scene.json
  std::filesystem::path reference_front;
  FrontTable reference;
  double hydrostatic_average = 0.0;
  bool shaded_render = true;  // key "render"
  harness::AnimationParams animation;  // the video `motion`
  ParticleRenderParams particles;  // 3D only
  // sph_run only (wcsph_run rejects these keys as unknown):
  bool choose_solver = false;
  PressureSolver solver = PressureSolver::Wcsph;
  PressureSolveParams solve;

  void read(ParamReader& r) {
    const SceneAndOverrides in(r);
    sim = in.params();
    dam = in.dam();
    used_scene = in.used_scene();
    r.document(kRunDocs);
    if (choose_solver) {
      r.document(kSolverChoiceDocs);
      r.get_enum("solver", solver, pressure_solver_names());
      solve.read_fields(r);
      solve.validate(r, sim);
      // The incompressible solvers' pressure passes have no minimum-image offsets yet.
      r.check("solver", solver == PressureSolver::Wcsph || sim.periodic_axes.empty(),
              "wcsph for a scene with periodic_axes (dfsph and iisph do not support periodic boundaries)");
    }
    r.get("t_end", t_end).get("sample_every", sample_every).get("frames", frames).get("image_size", image_size);
    r.get("rest_speed", rest_speed).get("report_times", report_times).get("front_T", front_T);
    r.get_path("reference_front", reference_front).get("hydrostatic_average", hydrostatic_average);
    if (!reference_front.empty() && !r.documenting()) {
      const std::string scene_file = used_scene ? " in the scene " + used_scene->file.string() + " or the spec" : "";
      r.check("reference_front", dam.active(), "a dam break (dam_a > 0" + scene_file + ") for a measured front");
      try {
        reference = read_front_table(reference_front);
      } catch (const FrontTableError& e) {
        throw r.fail(r.pointer_of("reference_front"), std::string("a table of the surge front: ") + e.what());
      }
    }
    r.check("hydrostatic_average", hydrostatic_average >= 0 && hydrostatic_average <= t_end,
            "0 (off) or a stretch of at most t_end seconds");
    r.check("hydrostatic_average", !(hydrostatic_average > 0 && !reference_front.empty()),
            "no hydrostatic measurement beside reference_front (both set the metric error)");
    r.check("t_end", t_end > 0, "a positive simulated time in seconds");
    r.check("sample_every", sample_every > 0, "a positive sampling interval in seconds");
    r.check("image_size", image_size >= 16 && image_size <= 2048, "a frame size of 16 to 2048 pixels");
    r.get("render", shaded_render).get("sphere_radius", particles.sphere_radius);
    r.check("sphere_radius", particles.sphere_radius > 0, "a positive radius in particle spacings");
    if (sim.dim == 3) {
      // The box and the up axis as the solver will see them (resolve_geometry, and the axis of
      // the largest |gravity| component by Wcsph::init's rule).
      const WcsphParams q = resolve_geometry(sim);
      int up = 2;
      for (int a = 0; a < 3; ++a)
        if (std::abs(q.gravity[static_cast<std::size_t>(a)]) > std::abs(q.gravity[static_cast<std::size_t>(up)])) up = a;
      particles.camera = default_particle_camera(Vec3{q.box_lo[0], q.box_lo[1], q.box_lo[2]},
                                                 Vec3{q.box_hi[0], q.box_hi[1], q.box_hi[2]}, up, image_size);
    }
    if (r.has("camera") || r.documenting()) view::read_camera(r.child("camera"), particles.camera);
    r.check("rest_speed", rest_speed > 0, "a positive speed");
    animation.read(r);
    // Times in ascending order: each is taken when the run first reaches it.
    check_times(r, "frames", frames, 0.0, t_end, "frame times within [0, t_end]");
    check_times(r, "report_times", report_times, 0.0, t_end, "report times within [0, t_end]");
    check_times(r, "front_T", front_T, 0.0, 1e300, "non-negative dimensionless times");
    if (solver == PressureSolver::Wcsph) {
      check_step_count(in.keys(), sim, sim.dt, "dt", t_end);
    } else {  // the incompressible CFL rule never goes below dt_min
      WcsphParams fixed = sim;
      fixed.time_step = TimeStepRule::Fixed;
      const bool cfl = sim.time_step == TimeStepRule::Cfl;
      check_step_count(cfl ? KeySources(r) : in.keys(), fixed, cfl ? solve.dt_min : sim.dt, cfl ? "dt_min" : "dt", t_end);
    }
    r.check("sample_every", t_end / sample_every <= kMaxSteps,
            "a sampling interval of at least t_end / " + short_number(kMaxSteps) + " = " +
                short_number(t_end / kMaxSteps) + " s");
    estimate_memory(in, r);
    r.finish();
  }

  static void check_times(const ParamReader& r, const std::string& key, const std::vector<double>& times, double lo,
                          double hi, const std::string& expected) {
    r.check(key, times.size() <= kMaxTimes, "at most " + std::to_string(kMaxTimes) + " times");
    r.check(key, std::is_sorted(times.begin(), times.end()), "times in ascending order");
    for (double t : times) r.check(key, t >= lo && t <= hi, expected);
  }

  // The solver, and what the case keeps until it ends: the frames (and renders) as float
  // RGB images, the series rows (a std::vector of doubles each).
  void estimate_memory(const SceneAndOverrides& in, const ParamReader& r) const {
    estimate_solver_memory(in);
    if (solver != PressureSolver::Wcsph)  // the solves' per-particle arrays: 6 doubles and a vector
      r.estimate_memory("solver", count_particles(sim).fluid * 8.0 * (6 + sim.dim),
                        "for the pressure solver's per-particle arrays");
    const double frame_bytes = 3.0 * 4.0 * image_size * image_size;
    const double render_bytes = sim.dim == 3 && shaded_render
                                    ? (3.0 * 4.0 + 8.0 + 4.0) * particles.camera.width * particles.camera.height
                                    : 0.0;
    r.estimate_memory("frames", static_cast<double>(frames.size()) * (frame_bytes + render_bytes),
                      "for " + std::to_string(frames.size()) + " frames of " + std::to_string(image_size) + " pixels");
    animation.estimate_memory(r, sim.dim == 3 && shaded_render ? double(particles.camera.width) * particles.camera.height
                                                               : double(image_size) * image_size);
    const double samples = std::floor(t_end / sample_every) + 2;
    const double row = 40.0;  // the vector's own 24 bytes and the allocator's 16
    const double per_sample = row + 6 * 8.0 + (dam.active() ? 2 * (row + 2 * 8.0) : 0.0);
    r.estimate_memory("sample_every", samples * per_sample,
                      "for the series (" + short_number(samples) + " samples)");
  }
};

// Dam-break front: the largest x of the fluid, and the column height at the left wall
// (highest particle within one spacing of it).
template <int Dim>
std::pair<double, double> front_and_column(const SphSolver<Dim>& s) {
  const auto& f = s.fluid();
  const double sp = s.params().spacing, x0 = s.params().box_lo[0];
  const int up = s.up_axis();
  double front = -1e300, col = 0.0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    front = std::max(front, f.x[i][0]);
    if (f.x[i][0] < x0 + sp) col = std::max(col, f.x[i][up] - s.params().box_lo[static_cast<std::size_t>(up)]);
  }
  return {front - x0, col};
}

template <int Dim>
void run_dim(const WcsphRunParams& p, harness::CaseContext& ctx) {
  const std::unique_ptr<SphSolver<Dim>> solver = make_pressure_solver<Dim>(p.solver, p.sim, p.solve, ctx.rng_seed);
  SphSolver<Dim>& s = *solver;
  const WcsphParams& q = s.params();
  const double floor_h = q.box_lo[static_cast<std::size_t>(s.up_axis())];
  const bool dam = p.dam.active();
  const double a = p.dam.width;
  double gnorm = 0;
  for (double c : q.gravity) gnorm += c * c;
  gnorm = std::sqrt(gnorm);
  const double tscale = dam ? p.dam.time_scale(gnorm) : 1.0;

  Series energy({"t", "kinetic", "density_error", "density_max", "min_pair", "max_height"});
  Series front({"T", "Z"}), column({"T", "H"});
  s.update_density();
  // The energy the flow can draw on: initial kinetic plus potential energy above the floor.
  // A peak kinetic energy above it means the scheme created energy (an instability).
  double available = s.kinetic_energy();
  for (const auto& x : s.fluid().x) available += s.fluid().mass * gnorm * std::abs(x[s.up_axis()] - floor_h);
  double ke_max = 0, t_peak = 0, density_max = 0, min_pair = 1e300, splash = -1e300;
  double last_slow_start = -1;  // start of the current run of samples below rest_speed
  std::size_t next_frame = 0, next_report = 0, next_front = 0;
  double next_sample = 0.0;
  const double n = static_cast<double>(s.fluid().size());
  double prevT = 0, prevZ = 0;
  auto sample = [&](double t) {
    const double ke = s.kinetic_energy();
    const double derr = s.mean_density_error(), dmax = s.max_density_ratio(), mp = s.min_pair_distance();
    const double top = s.max_height() - floor_h;
    energy.add_row({t, ke, derr, dmax, mp / q.spacing, top});
    if (ke > ke_max) { ke_max = ke; t_peak = t; splash = -1e300; }
    if (t > t_peak) splash = std::max(splash, top);
    density_max = std::max(density_max, dmax);
    min_pair = std::min(min_pair, mp);
    const double vrms = std::sqrt(2.0 * ke / (s.fluid().mass * n));
    if (vrms < p.rest_speed) { if (last_slow_start < 0) last_slow_start = t; }
    else last_slow_start = -1;
    while (next_report < p.report_times.size() && t + 1e-12 >= p.report_times[next_report]) {
      ctx.out.metric("ke_t" + std::to_string(next_report), ke);
      ctx.out.metric("density_error_t" + std::to_string(next_report), derr);
      ++next_report;
    }
    if (dam) {
      const auto [xf, hc] = front_and_column(s);
      const double T = t * tscale, Z = xf / a;
      front.add_row({T, Z});
      column.add_row({T, hc / p.dam.height});
      while (next_front < p.front_T.size() && T >= p.front_T[next_front]) {
        const double f = p.front_T[next_front];
        const double z = T > prevT ? prevZ + (Z - prevZ) * (f - prevT) / (T - prevT) : Z;
        ctx.out.metric("front_Z_T" + std::to_string(next_front), z);
        ++next_front;
      }
      prevT = T;
      prevZ = Z;
    }
  };
  std::int64_t steps_total = 0;
  double compression_sum = 0, compression_max = 0, dt_sum = 0;
  std::int64_t density_iterations = 0, divergence_iterations = 0;
  HydrostaticProbe<Dim> tank(p.hydrostatic_average > 0 ? s.fluid().size() : 0);
  const std::vector<double> animation_times =
      ctx.wants_animation("motion") ? p.animation.times(p.t_end) : std::vector<double>{};
  const harness::AnimationStyle animation_style{p.animation.fps, animation_view(Dim, p.shaded_render)};
  std::size_t next_animation = 0;
  while (true) {
    const double t = s.time();
    if (t + 1e-12 >= next_sample) {
      sample(t);
      next_sample += p.sample_every;
    }
    while (next_frame < p.frames.size() && t + 1e-12 >= p.frames[next_frame]) {
      ctx.out.image("frame" + std::to_string(next_frame), render_frame(s, p.image_size));
      if (ctx.wants("vtk")) ctx.out.particles("particles", particle_frame(s));  // VTK field output
      if constexpr (Dim == 3)
        if (p.shaded_render) ctx.out.image("render" + std::to_string(next_frame), render_particles(s, p.particles));
      ++next_frame;
    }
    // The video's frames, each when the run first reaches its time.
    while (next_animation < animation_times.size() && t + 1e-12 >= animation_times[next_animation]) {
      ctx.out.animation_frame("motion", animation_frame(s, p.image_size, p.shaded_render, p.particles), t, animation_style);
      ++next_animation;
    }
    if (t >= p.t_end - 1e-12) break;
    s.step();
    ++steps_total;
    const double compression = s.mean_compression();
    compression_sum += compression;
    compression_max = std::max(compression_max, compression);
    dt_sum += s.last_dt();
    density_iterations += s.last_solve().density_iterations;
    divergence_iterations += s.last_solve().divergence_iterations;
    if (p.hydrostatic_average > 0 && s.time() >= p.t_end - p.hydrostatic_average - 1e-12) tank.add_step(s);
    ctx.progress.steps(static_cast<std::int64_t>(s.time() / p.t_end * 1000), 1000);
  }
  ctx.out.series("energy", std::move(energy));
  if (dam) {
    // Front metrics never reached (a short run) are recorded as −1.
    for (; next_front < p.front_T.size(); ++next_front) ctx.out.metric("front_Z_T" + std::to_string(next_front), -1.0);
    ctx.out.metric("residual_height", column.rows.empty() ? 0.0 : column.rows.back()[1]);
    if (!p.reference_front.empty()) {
      std::vector<double> Ts, Zs;
      for (const auto& row : front.rows) {
        Ts.push_back(row[0]);
        Zs.push_back(row[1]);
      }
      const FrontError e = front_rms_error(p.reference, Ts, Zs);
      if (e.points == 0)
        ctx.out.warning("the run covers no point of the measured front " + p.reference_front.string() +
                        " (metric error −1)");
      ctx.out.metric("error", e.rms);
      ctx.out.metric("front_error_points", e.points);
      ctx.out.metric("front_T_end", Ts.empty() ? 0.0 : Ts.back());
    }
    ctx.out.series("front", std::move(front));
    ctx.out.series("column", std::move(column));
  }
  if (p.hydrostatic_average > 0) {
    const HydrostaticResult h = tank.result(s, gnorm);
    ctx.out.metric("density_deviation_mean", 100.0 * h.density_deviation_mean);
    ctx.out.metric("density_deviation_max", 100.0 * h.density_deviation_max);
    ctx.out.metric("pressure_error", h.pressure_error);
    ctx.out.metric("error", 100.0 * h.density_deviation_mean);
  }
  ctx.out.metric("particles", n);
  ctx.out.metric("steps", static_cast<double>(steps_total));
  ctx.out.metric("ke_max", ke_max);
  ctx.out.metric("energy_gain", available > 0 ? ke_max / available : 0.0);
  ctx.out.metric("ke_final", s.kinetic_energy());
  ctx.out.metric("time_to_rest", last_slow_start >= 0 ? last_slow_start : -1.0);
  ctx.out.metric("density_error_final", s.mean_density_error());
  ctx.out.metric("density_max", density_max);
  ctx.out.metric("min_pair_distance", min_pair / q.spacing);
  ctx.out.metric("wall_clamps", static_cast<double>(s.wall_clamps()));
  ctx.out.metric("splash_height", splash > -1e299 ? splash : 0.0);
  double total = 0;
  for (const auto& [name, seconds] : s.phase_times()) {
    ctx.out.timing("phase_" + name, seconds);
    total += seconds;
  }
  if (p.choose_solver) {
    const double steps = std::max<double>(1.0, static_cast<double>(steps_total));
    ctx.out.metric("dt_mean", dt_sum / steps);
    ctx.out.metric("density_error_mean", 100.0 * compression_sum / steps);
    ctx.out.metric("density_error_max", 100.0 * compression_max);
    ctx.out.metric("iterations_mean", static_cast<double>(density_iterations + divergence_iterations) / steps);
    ctx.out.metric("density_iterations_mean", static_cast<double>(density_iterations) / steps);
    ctx.out.metric("divergence_iterations_mean", static_cast<double>(divergence_iterations) / steps);
    ctx.out.metric("unconverged_solves", static_cast<double>(s.unconverged_solves()));
    if (s.unconverged_solves() > 0) {
      const UnconvergedSolve& u = s.first_unconverged();
      ctx.out.warning(fmt::format("{} pressure solves stopped at their iteration cap; the first at step {} in phase '{}': "
                                  "mean error {:.3g} % > tolerance {:.3g} % after {} iterations",
                                  s.unconverged_solves(), u.step, u.phase, 100 * u.error, 100 * u.tolerance, u.iterations));
    }
    ctx.out.timing("seconds_per_simulated_second", s.time() > 0 ? total / s.time() : 0.0);
  }
  ctx.out.timing("step_mean", steps_total > 0 ? total / static_cast<double>(steps_total) : 0.0);
  ctx.out.timing("us_per_particle_step", steps_total > 0 ? 1e6 * total / (static_cast<double>(steps_total) * n) : 0.0);
}

void run_wcsph(const WcsphRunParams& p, harness::CaseContext& ctx) {
  write_used_scene(p.used_scene, ctx.out);
  dispatch_dim(p.sim.dim, [&]<int Dim>() { run_dim<Dim>(p, ctx); });
}

// sph_run: the same run with the pressure solver of key `solver`.
struct SphRunParams : WcsphRunParams {
  void read(ParamReader& r) {
    choose_solver = true;
    WcsphRunParams::read(r);
  }
};

void run_sph(const SphRunParams& p, harness::CaseContext& ctx) { run_wcsph(p, ctx); }

}  // namespace

harness::SolverInfo wcsph_run_solver() {
  return harness::make_solver<WcsphRunParams>("wcsph_run", "sph", 3,
                                              "Weakly compressible SPH (2D/3D) of a scene: energy, density, frames",
                                              run_wcsph);
}

harness::SolverInfo sph_run_solver() {
  return harness::make_solver<SphRunParams>(
      "sph_run", "sph", 1, "SPH (2D/3D) of a scene with the pressure solver of `solver` (WCSPH, DFSPH, IISPH)", run_sph);
}

}  // namespace lumiflow::sph
