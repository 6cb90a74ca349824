// Solver "wcsph_stability": the largest stable time step of a WCSPH scene. Runs the scene
// for t_end at each dt of a list and records whether it blows up (BlowUpError: NaN,
// particles leaving the domain, runaway kinetic energy), at which step and in which phase.
//
// Parameters: kStabilityDocs below, the scene and every WcsphParams key, as for wcsph_run
// (types, defaults and bounds: docs/parameters.md).
//
// Outputs: series `stability`, one row per dt, a row of a stability map (dt, stable,
// blowup_step, blowup_phase, ke_final, cfl = dt c0 / h, viscous = dt ν / h²): blowup_step −1
// and blowup_phase 0 for a stable run, otherwise the step and the phase of the BlowUpError,
// numbered by kBlowUpPhases (1 density, 2 pressure, 3 accelerations, 4 integrate; −1 any other);
// metrics largest_stable_dt (0 if none), largest_stable_cfl, smallest_unstable_dt (−1 if
// none), blowup_step (at the smallest unstable dt, −1 if none), sound_speed, h, and
// kinematic_viscosity ν (m²/s: μ/ρ0 for Müller's form, μ/m for the seed's massless form, whose
// μ is an effective μ/m), for the bounds dt ≤ λ h / c0 and dt ≤ λ h² / ν a map is drawn with.
#include <algorithm>
#include <cmath>
#include <iterator>
#include <string>

#include "core/blowup.h"
#include "core/dispatch_dim.h"
#include "sph/drivers/scene_params.h"
#include "sph/drivers/sph_solvers.h"
#include "sph/wcsph/wcsph.h"

namespace lumiflow::sph {
namespace {

constexpr ParamDoc kStabilityDocs[] = {
    {"dts", "s", "the time steps to try, ascending"},
    {"t_end", "s", "simulated time of each try"},
};

struct WcsphStabilityParams {
  WcsphParams sim;
  std::vector<double> dts{0.0005, 0.001, 0.002, 0.004, 0.008};
  double t_end = 0.5;
  std::optional<harness::UsedScene> used_scene;  // the scene file as read, for the case's scene.json

  void read(ParamReader& r) {
    const SceneAndOverrides in(r);
    sim = in.params();
    used_scene = in.used_scene();
    r.document(kStabilityDocs);
    r.get("dts", dts).get("t_end", t_end);
    r.check("dts", !dts.empty() && std::is_sorted(dts.begin(), dts.end()), "an ascending list of time steps");
    r.check("dts", dts.size() <= kMaxTimes, "at most " + std::to_string(kMaxTimes) + " time steps");
    for (double d : dts) r.check("dts", d > 0 && d <= 1e3, "positive time steps of at most 1e3 s");
    r.check("t_end", t_end > 0, "a positive simulated time");
    // Every try runs the fixed-step rule: at most kMaxSteps steps each (the count is formed
    // only after this check, so it cannot overflow).
    WcsphParams fixed = sim;
    fixed.time_step = TimeStepRule::Fixed;
    for (double d : dts) check_step_count(KeySources(r), fixed, d, "dts", t_end);
    estimate_solver_memory(in);  // one try at a time
    r.finish();
  }
};

// The phases of a WCSPH step in which a BlowUpError can stop it, numbered from 1 in the order of
// the step (wcsph/wcsph.h) for the map's blowup_phase column.
inline constexpr const char* kBlowUpPhases[] = {"density", "pressure", "accelerations", "integrate"};

double blowup_phase_code(const std::string& phase) {
  for (std::size_t k = 0; k < std::size(kBlowUpPhases); ++k)
    if (phase == kBlowUpPhases[k]) return static_cast<double>(k + 1);
  return -1.0;
}

// ν of the viscosity term: Müller's form takes μ in Pa·s (ν = μ/ρ0); the seed's massless form
// is Müller's divided by the particle mass, so its μ is an effective μ/m and ν = μ/m.
double kinematic_viscosity(const WcsphParams& p, double mass) {
  return p.viscosity_form == ViscosityForm::Muller ? p.viscosity / p.rho0 : p.viscosity / mass;
}

template <int Dim>
void run_dim(const WcsphStabilityParams& p, harness::CaseContext& ctx) {
  Series table({"dt", "stable", "blowup_step", "blowup_phase", "ke_final", "cfl", "viscous"});
  double nu = 0;
  double largest = 0, smallest_unstable = -1, blow_step = -1, c0 = 0;
  for (std::size_t k = 0; k < p.dts.size(); ++k) {
    WcsphParams sim = p.sim;
    sim.dt = p.dts[k];
    sim.time_step = TimeStepRule::Fixed;
    Wcsph<Dim> s(sim, ctx.rng_seed);
    c0 = s.eos().sound_speed();
    nu = kinematic_viscosity(sim, s.fluid().mass);
    const auto steps = static_cast<std::int64_t>(std::ceil(p.t_end / sim.dt - 1e-9));
    double stable = 1, step_of = -1, phase = 0, ke = 0;
    try {
      for (std::int64_t i = 0; i < steps; ++i) s.step();
      ke = s.kinetic_energy();
    } catch (const BlowUpError& e) {
      stable = 0;
      step_of = static_cast<double>(e.step());
      phase = blowup_phase_code(e.phase());
    }
    table.add_row({sim.dt, stable, step_of, phase, ke, sim.dt * c0 / sim.h, sim.dt * nu / (sim.h * sim.h)});
    if (stable > 0 && smallest_unstable < 0) largest = sim.dt;
    if (stable == 0 && smallest_unstable < 0) {
      smallest_unstable = sim.dt;
      blow_step = step_of;
    }
    ctx.progress.steps(static_cast<std::int64_t>(k + 1), static_cast<std::int64_t>(p.dts.size()));
  }
  ctx.out.series("stability", std::move(table));
  ctx.out.metric("largest_stable_dt", largest);
  ctx.out.metric("largest_stable_cfl", largest * c0 / p.sim.h);
  ctx.out.metric("smallest_unstable_dt", smallest_unstable);
  ctx.out.metric("blowup_step", blow_step);
  ctx.out.metric("sound_speed", c0);
  ctx.out.metric("h", p.sim.h);
  ctx.out.metric("kinematic_viscosity", nu);
}

void run_stability(const WcsphStabilityParams& p, harness::CaseContext& ctx) {
  write_used_scene(p.used_scene, ctx.out);
  dispatch_dim(p.sim.dim, [&]<int Dim>() { run_dim<Dim>(p, ctx); });
}

}  // namespace

harness::SolverInfo wcsph_stability_solver() {
  return harness::make_solver<WcsphStabilityParams>(
      "wcsph_stability", "sph", 2, "Largest stable WCSPH time step of a scene (blow-up detection)", run_stability);
}

}  // namespace lumiflow::sph
