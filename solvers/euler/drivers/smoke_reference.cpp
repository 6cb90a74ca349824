// Solvers "euler_smoke_state" and "euler_smoke_vs_reference": one smoke setting against a
// shared reference run of the same scene, for cost–accuracy studies of the grid solver (the
// Poisson solver and its tolerance, the resolution, the time step and the advection scheme).
//
// Both run a scene (refined `refine` times: smoke/refinement.h) for `time` simulated seconds.
// euler_smoke_state writes the final state, the producer of the shared reference;
// euler_smoke_vs_reference runs the case's setting and compares it with the reference, which
// is euler_smoke_state on the case's parameters with the reference_* keys put in (a finer
// grid, a tighter Poisson tolerance, a smaller Courant number, another advection scheme), so
// that every setting of a study compares against one reference run.
//
// Parameters: kSmokeRunDocs and kVsReferenceDocs below, and every SmokeParams key
// (smoke/smoke_solver.h); `lumiflow list --solvers --params` gives types, defaults and bounds.
//
// Outputs of euler_smoke_state: series density, u, v[, w] (column value, the fields in storage
// order, 17 digits); metrics mass, plume_height, steps, refine.
// Outputs of euler_smoke_vs_reference: metrics error (= density_error, the studies' error
// measure: ∫|ρ − R ρ_ref| / ∫ R ρ_ref, R the restriction to the case's grid),
// velocity_error (‖u − R u_ref‖₂/‖R u_ref‖₂ over the faces), mass and mass_error
// (|m − m_ref|/m_ref), plume_height and height_error (|z − z_ref|/z_ref, z the centre of mass
// of the smoke), worst_max_div (the largest divergence left after a projection), final_max_div,
// mean_iterations, max_cfl (the largest face speed × dt/h after a step), steps, cells;
// blew_up (0 or 1), blowup_step and blowup_phase (the phase's number in the step, 1 sources …
// 6 advect_scalars; 0 and 0 when bounded): with catch_blowup a blow-up is a result, and the
// comparisons are then left out; image density_final (one channel). Timings run_s (the
// simulation, not the comparison) and seconds_per_simulated_second.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/blowup.h"
#include "core/dispatch_dim.h"
#include "core/stopwatch.h"
#include "euler/drivers/euler_solvers.h"
#include "euler/drivers/scene_file.h"
#include "euler/smoke/refinement.h"
#include "euler/smoke/smoke_solver.h"

namespace lumiflow::euler {
namespace {

constexpr ParamDoc kSmokeRunDocs[] = {
    {"scene", "", "the scene file, experiments/scenes/euler/*.json (smoke/scene.h)"},
    {"refine", "", "cells per axis of the scene's cell: the scene refined this many times (smoke/refinement.h)"},
    {"time", "s", "simulated time; a whole number of steps of dt unless cfl sets the step"},
    {"cfl", "", "0: the step is dt; else the step is cfl · h / cfl_speed (h the refined cell), shortened to a "
                "whole number of steps in `time`"},
    {"cfl_speed", "", "the speed the Courant number cfl refers to (e.g. the plume's largest face speed)"},
    {"poisson_setting", "", "\"<solver>\" or \"<solver>:<tolerance>\": sets projection.solver and "
                            "projection.tolerance (\"\": as projection gives them)"},
};

constexpr ParamDoc kVsReferenceDocs[] = {
    {"reference_refine", "", "the reference's refine: a multiple of refine (0: the case's)"},
    {"reference_poisson", "", "the reference's poisson_setting"},
    {"reference_cfl", "", "the reference's cfl (0: the case's time step)"},
    {"reference_advection", "", "the reference's velocity advection as \"<scheme>:<backtrace>\" (\"\": the case's)"},
    {"catch_blowup", "", "a blow-up is a result (blew_up 1, its step and phase) instead of a failed case"},
};

constexpr const char* kPoissonSettingExpected =
    "\"<solver>\" or \"<solver>:<tolerance>\", a solver of projection/poisson_solver.h's table and a tolerance "
    "in (0, 1)";
constexpr const char* kAdvectionSettingExpected =
    "\"<scheme>:<backtrace>\" (semi_lagrangian, maccormack or bfecc; euler or rk2)";

// What a setting check expects, with what was wrong when there is something (the documentation
// lists the expectation alone).
std::string expectation(const char* expected, const std::string& problem, const ParamReader& r) {
  return problem.empty() || r.documenting() ? std::string(expected) : std::string(expected) + " (" + problem + ")";
}

// "<solver>[:<tolerance>]" into the projection's parameters; returns what is wrong ("" when
// nothing is).
std::string apply_poisson_setting(const std::string& setting, PoissonParams& p) {
  const std::size_t colon = setting.find(':');
  const std::string solver = setting.substr(0, colon);
  const auto& names = poisson_solver_names();
  if (std::find(names.begin(), names.end(), solver) == names.end())
    return fmt::format("unknown Poisson solver \"{}\" (known: {})", solver, fmt::join(names, ", "));
  p.solver = solver;
  if (colon == std::string::npos) return "";
  const std::string number = setting.substr(colon + 1);
  char* end = nullptr;
  const double tol = std::strtod(number.c_str(), &end);
  if (number.empty() || end != number.c_str() + number.size() || !(tol > 0 && tol < 1))
    return "a tolerance in (0, 1) after the colon, got \"" + number + "\"";
  p.tolerance = tol;
  return "";
}

// "<scheme>:<backtrace>" into advection parameters.
std::string apply_advection_setting(const std::string& setting, AdvectionParams& p) {
  const std::size_t colon = setting.find(':');
  const std::string scheme = setting.substr(0, colon);
  const std::string trace = colon == std::string::npos ? "" : setting.substr(colon + 1);
  bool found_scheme = false, found_trace = false;
  for (const auto& [name, value] : kAdvectionSchemes)
    if (name == scheme) found_scheme = true, p.scheme = value;
  for (const auto& [name, value] : kBacktraces)
    if (name == trace) found_trace = true, p.backtrace = value;
  if (!found_scheme) return "unknown scheme \"" + scheme + "\"";
  if (!found_trace) return "unknown back-trace \"" + trace + "\"";
  return "";
}

struct SmokeRunParams {
  std::filesystem::path scene;
  int dim = 2;
  Scene<2> scene2;  // refined
  Scene<3> scene3;
  harness::UsedScene used_scene;  // the file as read (before refinement), for the case's scene.json
  int refine = 1;
  double time = 0.6;
  double cfl = 0.0;
  double cfl_speed = 1.0;
  std::string poisson_setting;
  SmokeParams smoke;
  int steps = 1;  // derived: time / dt

  // Reads the keys above and SmokeParams' (not finish(): the callers add their own).
  void read(ParamReader& r) {
    r.document(kSmokeRunDocs);
    r.require_path("scene", scene);
    const Json overrides = read_scene_overrides(r);
    std::optional<SceneFile> file;  // none when documenting
    if (!r.documenting()) file.emplace(scene, overrides, r);
    r.get_in("refine", refine, 1, 64).get("time", time).get("cfl", cfl).get("cfl_speed", cfl_speed);
    r.get("poisson_setting", poisson_setting);
    r.check("time", time > 0 && time <= 1e6, "a positive simulated time of at most 1e6 s");
    r.check("cfl", cfl >= 0 && cfl <= 1e3, "0 (the step is dt) or a Courant number of at most 1e3");
    r.check("cfl_speed", cfl_speed > 0 && cfl_speed <= 1e6, "a positive speed of at most 1e6");
    r.check("cfl", cfl == 0 || !r.has("dt"), "no dt beside a Courant number (cfl sets the step)");
    smoke.read(r);
    if (!poisson_setting.empty() || r.documenting()) {
      const std::string problem = apply_poisson_setting(poisson_setting, smoke.projection.poisson);
      r.check("poisson_setting", poisson_setting.empty() || problem.empty(),
              expectation(kPoissonSettingExpected, problem, r));
    }
    if (!file) return;
    used_scene = file->used_scene();
    dim = file->dim();
    scene2 = refine_scene(file->scene2(), refine);
    scene3 = refine_scene(file->scene3(), refine);
    const double h = (dim == 2 ? file->scene2().cell_size : file->scene3().cell_size) / refine;
    if (cfl > 0) {
      const double longest = cfl * h / cfl_speed;
      const double n = std::ceil(time / longest * (1 - 1e-12));
      r.check("cfl", n <= kMaxSteps, "a step that fits `time` at most " + std::to_string(kMaxSteps) + " times");
      steps = static_cast<int>(std::max(1.0, n));
      smoke.dt = time / steps;
    } else {
      const double n = std::round(time / smoke.dt);
      r.check("time", n >= 1 && n <= kMaxSteps && std::abs(n * smoke.dt - time) <= 1e-9 * time,
              "a whole number of steps of dt (1 to " + std::to_string(kMaxSteps) + ")");
      steps = static_cast<int>(n);
    }
    dispatch_dim(dim, [&]<int Dim>() {
      const Scene<Dim>& sc = scene_of<Dim>();
      r.estimate_memory("refine", SmokeSolver<Dim>::estimated_bytes(sc, smoke) + 2 * state_bytes<Dim>(sc),
                        fmt::format("for the scene refined {} times and its final state", refine));
    });
  }

  template <int Dim>
  const Scene<Dim>& scene_of() const {
    if constexpr (Dim == 2) return scene2;
    else return scene3;
  }
  // The final fields as doubles (the series' text takes about three times as much).
  template <int Dim>
  static double state_bytes(const Scene<Dim>& sc) {
    double cells = 1, faces = 0;
    for (int a = 0; a < Dim; ++a) cells *= sc.size[a];
    for (int a = 0; a < Dim; ++a) faces += cells / sc.size[a] * (sc.size[a] + 1.0);
    return 8 * (cells + faces);
  }
};

struct StateParams : SmokeRunParams {
  void read(ParamReader& r) {
    SmokeRunParams::read(r);
    r.finish();
    // The state as series, a row (a std::vector) per value, and their CSV text.
    if (!r.documenting())
      dispatch_dim(dim, [&]<int Dim>() {
        r.estimate_memory("refine", 10 * state_bytes<Dim>(scene_of<Dim>()), "for the final state's series");
      });
  }
};

struct VsReferenceParams : SmokeRunParams {
  int reference_refine = 0;
  std::string reference_poisson = "mgpcg:1e-10";
  double reference_cfl = 0.0;
  std::string reference_advection;
  bool catch_blowup = false;

  void read(ParamReader& r) {
    SmokeRunParams::read(r);
    r.document(kVsReferenceDocs);
    r.get_in("reference_refine", reference_refine, 0, 64).get("reference_poisson", reference_poisson);
    r.get_in("reference_cfl", reference_cfl, 0.0, 1e3).get("reference_advection", reference_advection);
    r.get("catch_blowup", catch_blowup);
    r.check("reference_refine", reference_refine == 0 || reference_refine % refine == 0,
            "a multiple of refine (the reference's cells must tile the case's)");
    PoissonParams poisson;
    const std::string poisson_problem = apply_poisson_setting(reference_poisson, poisson);
    r.check("reference_poisson", poisson_problem.empty(), expectation(kPoissonSettingExpected, poisson_problem, r));
    if (!reference_advection.empty() || r.documenting()) {
      AdvectionParams a;
      const std::string problem = apply_advection_setting(reference_advection, a);
      r.check("reference_advection", reference_advection.empty() || problem.empty(),
              expectation(kAdvectionSettingExpected, problem, r));
    }
    r.finish();
    if (r.documenting()) return;
    // The reference's state, read back and restricted to the case's grid.
    const int ratio = (reference_refine == 0 ? refine : reference_refine) / refine;
    dispatch_dim(dim, [&]<int Dim>() {
      r.estimate_memory("reference_refine", 4.0 * std::pow(ratio, Dim) * state_bytes<Dim>(scene_of<Dim>()),
                        fmt::format("for the reference's state, {} times finer, as text and as numbers", ratio));
    });
  }

  // The reference: euler_smoke_state on the case's parameters with the reference_* keys in.
  void artifacts(harness::ArtifactNeeds& needs) const {
    Json ref = needs.case_params();
    for (const char* key : {"reference_refine", "reference_poisson", "reference_cfl", "reference_advection",
                            "catch_blowup"})
      ref.erase(key);
    if (reference_refine > 0) ref["refine"] = reference_refine;
    ref["poisson_setting"] = reference_poisson;
    if (reference_cfl > 0) {
      ref.erase("dt");
      ref["cfl"] = reference_cfl;
    }
    if (!reference_advection.empty()) {
      const std::size_t colon = reference_advection.find(':');
      ref["advection"] = {{"scheme", reference_advection.substr(0, colon)},
                          {"backtrace", reference_advection.substr(colon + 1)}};
    }
    needs.need("reference", "euler_smoke_state", std::move(ref), needs.rng_seed());
  }
};

const char* const kAxisNames[3] = {"u", "v", "w"};

Series field_series(const std::vector<double>& values) {
  Series s({"value"});
  for (double v : values) s.add_row({v});
  return s;
}

// A field as euler_smoke_state wrote it, checked against the expected sample count.
std::vector<double> stored_field(const harness::StoredArtifact& a, const std::string& name, std::ptrdiff_t count) {
  const std::string text = a.csv_text(name);
  std::vector<double> values;
  values.reserve(static_cast<std::size_t>(count));
  const char* p = text.c_str();
  const char* line_end = std::strchr(p, '\n');  // the header
  p = line_end ? line_end + 1 : p + text.size();
  while (*p) {
    char* end = nullptr;
    values.push_back(std::strtod(p, &end));
    if (end == p) throw std::runtime_error("reference " + a.id() + ": series " + name + ": not a number");
    p = end;
    while (*p == '\n' || *p == '\r') ++p;
  }
  if (static_cast<std::ptrdiff_t>(values.size()) != count)
    throw std::runtime_error(fmt::format("reference {}: series {} has {} values, the refined grid {}", a.id(), name,
                                         values.size(), count));
  return values;
}

struct RunRecord {
  double worst_max_div = 0, sum_iterations = 0, max_cfl = 0, seconds = 0;
  int steps_done = 0;
  std::optional<BlowUpError> blowup;
};

template <int Dim>
RunRecord simulate(const SmokeRunParams& p, SmokeSolver<Dim>& solver, harness::CaseContext& ctx, bool catch_blowup) {
  RunRecord rec;
  const Stopwatch watch;
  try {
    for (int s = 1; s <= p.steps; ++s) {
      const StepStats st = solver.step();
      rec.worst_max_div = std::max(rec.worst_max_div, st.projection.max_divergence_after);
      rec.sum_iterations += st.projection.poisson.iterations;
      rec.max_cfl = std::max(rec.max_cfl, solver.grid().max_speed() * p.smoke.dt / solver.grid().h);
      rec.steps_done = s;
      ctx.progress.steps(s, p.steps);
    }
  } catch (const BlowUpError& e) {
    if (!catch_blowup) throw;
    rec.blowup = e;
  }
  rec.seconds = watch.seconds();
  return rec;
}

template <int Dim>
void run_state_dim(const StateParams& p, harness::CaseContext& ctx) {
  SmokeSolver<Dim> solver(p.scene_of<Dim>(), p.smoke);
  simulate<Dim>(p, solver, ctx, false);
  const MacGrid<Dim>& g = solver.grid();
  ctx.out.series("density", field_series(g.density.data));
  for (int a = 0; a < Dim; ++a) ctx.out.series(kAxisNames[a], field_series(g.vel[a].data));
  ctx.out.metric("mass", g.smoke_mass());
  ctx.out.metric("plume_height", plume_height(g));
  ctx.out.metric("steps", p.steps);
  ctx.out.metric("refine", p.refine);
}

void run_state(const StateParams& p, harness::CaseContext& ctx) {
  ctx.out.scene("scene", p.used_scene);
  dispatch_dim(p.dim, [&]<int Dim>() { run_state_dim<Dim>(p, ctx); });
}

int phase_number(const std::string& phase) {
  for (int ph = 0; ph < kPhaseCount; ++ph)
    if (phase == phase_name(ph)) return ph + 1;
  return kPhaseCount + 1;  // a check outside the named phases
}

template <int Dim>
void run_vs_reference_dim(const VsReferenceParams& p, harness::CaseContext& ctx) {
  // Step 1: the setting under study, timed.
  SmokeSolver<Dim> solver(p.scene_of<Dim>(), p.smoke);
  const RunRecord rec = simulate<Dim>(p, solver, ctx, p.catch_blowup);
  const MacGrid<Dim>& g = solver.grid();
  ctx.out.timing("run_s", rec.seconds);
  ctx.out.timing("seconds_per_simulated_second", rec.seconds / (rec.steps_done * p.smoke.dt));
  ctx.out.metric("steps", p.steps);
  ctx.out.metric("cells", static_cast<double>(g.cell_count()));
  ctx.out.metric("max_cfl", rec.max_cfl);
  ctx.out.metric("blew_up", rec.blowup ? 1.0 : 0.0);
  ctx.out.metric("blowup_step", rec.blowup ? static_cast<double>(rec.blowup->step()) : 0.0);
  ctx.out.metric("blowup_phase", rec.blowup ? phase_number(rec.blowup->phase()) : 0);
  if (rec.blowup) {
    ctx.out.warning(rec.blowup->what());
    return;
  }
  ctx.out.metric("worst_max_div", rec.worst_max_div);
  ctx.out.metric("final_max_div", g.max_abs_divergence());
  ctx.out.metric("mean_iterations", rec.sum_iterations / p.steps);
  // Step 2: the reference, restricted to the case's grid.
  const harness::StoredArtifact& a = ctx.artifact("reference");
  const int ratio = static_cast<int>(a.metric("refine")) / p.refine;
  Field<Dim> ref_density = g.density;
  ref_density.size = g.density.size * ratio;
  ref_density.data = stored_field(a, "density", volume<Dim>(ref_density.size));
  ref_density = restrict_cells(ref_density, ratio);
  // Step 3: the errors.
  double diff = 0, norm = 0;
  for (std::size_t i = 0; i < g.density.data.size(); ++i) {
    diff += std::abs(g.density.data[i] - ref_density.data[i]);
    norm += std::abs(ref_density.data[i]);
  }
  const double density_error = norm > 0 ? diff / norm : diff;
  double vdiff = 0, vnorm = 0;
  for (int ax = 0; ax < Dim; ++ax) {
    Field<Dim> fine = g.vel[ax];
    for (int b = 0; b < Dim; ++b) fine.size[b] = b == ax ? (fine.size[b] - 1) * ratio + 1 : fine.size[b] * ratio;
    fine.data = stored_field(a, kAxisNames[ax], volume<Dim>(fine.size));
    const Field<Dim> ref = restrict_faces(fine, ax, ratio);
    for (std::size_t i = 0; i < ref.data.size(); ++i) {
      const double d = g.vel[ax].data[i] - ref.data[i];
      vdiff += d * d;
      vnorm += ref.data[i] * ref.data[i];
    }
  }
  const double mass = g.smoke_mass(), ref_mass = a.metric("mass");
  const double height = plume_height(g), ref_height = a.metric("plume_height");
  ctx.out.metric("error", density_error);
  ctx.out.metric("density_error", density_error);
  ctx.out.metric("velocity_error", vnorm > 0 ? std::sqrt(vdiff / vnorm) : std::sqrt(vdiff));
  ctx.out.metric("mass", mass);
  ctx.out.metric("mass_error", ref_mass > 0 ? std::abs(mass - ref_mass) / ref_mass : std::abs(mass));
  ctx.out.metric("plume_height", height);
  ctx.out.metric("height_error", ref_height > 0 ? std::abs(height - ref_height) / ref_height : std::abs(height));
  if constexpr (Dim == 2) {
    Image im(g.n[0], g.n[1], 1);
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) im.at(i, g.n[1] - 1 - j) = static_cast<float>(g.density({i, j}));
    ctx.out.image("density_final", std::move(im));
  }
}

void run_vs_reference(const VsReferenceParams& p, harness::CaseContext& ctx) {
  ctx.out.scene("scene", p.used_scene);
  dispatch_dim(p.dim, [&]<int Dim>() { run_vs_reference_dim<Dim>(p, ctx); });
}

}  // namespace

harness::SolverInfo smoke_state_solver_info() {
  return harness::make_solver<StateParams>(
      "euler_smoke_state", "euler", 1,
      "a smoke scene (refined, for a simulated time) and its final state: the reference of euler_smoke_vs_reference",
      run_state);
}

harness::SolverInfo smoke_vs_reference_solver_info() {
  return harness::make_solver<VsReferenceParams>(
      "euler_smoke_vs_reference", "euler", 1,
      "a smoke setting against a shared reference run (finer grid, tighter Poisson tolerance, smaller step): "
      "density and velocity error, mass, plume height, divergence, blow-ups; and time",
      run_vs_reference);
}

}  // namespace lumiflow::euler
