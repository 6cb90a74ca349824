// Parameters of the incompressible pressure solvers, DFSPH (Bender & Koschier 2015, 2017) and
// IISPH (Ihmsen et al. 2014), beside the scene and physics keys of WcsphParams
// (wcsph/wcsph_params.h; the Tait keys stiffness, gamma, sound_speed are unused, except that
// the blow-up energy limit includes ½ M c0²).
//
// The keys: kPressureSolveDocs below (types, defaults, bounds: docs/parameters.md). Why the
// warm start keeps half by default: DFSPH with warm_start_factor 0.5 lets a tank at rest settle
// (1.0 kept it sloshing: its iterations only add stiffness, so an overshoot is not taken back);
// 1.0 cuts the iterations of the 3D dam break from 29.6 to 8.2 + 1.3 a step at the same mean
// compression (first 120 steps).
// Time step (keys of WcsphParams): time_step "cfl": dt = clamp(cfl · spacing / v_max, dt_min,
// dt) with v_max = max_i |v_i + dt a_i| over the velocities after the non-pressure forces of
// the longest step (Ihmsen et al. 2014: λ = 0.4, d the particle diameter); "fixed": dt.
// `cfl` in (0, 1] (WcsphParams' check), dt the longest step.
//
// A solve that stops at its cap above its tolerance does not stop the run: the solver counts
// it and keeps the first (step, phase, error), which the driver reports as a warning.
#pragma once
#include "core/param_reader.h"
#include "sph/wcsph/wcsph_params.h"

namespace lumiflow::sph {

inline constexpr ParamDoc kPressureSolveDocs[] = {
    {"density_tolerance", "", "the constant-density solve stops when the mean predicted compression "
                              "mean_i max(ρ*_i/ρ0 − 1, 0) is at most this (1e-4 = 0.01 %)"},
    {"divergence_tolerance", "", "DFSPH: the divergence-free solve stops when dt · mean_i max(Dρ_i/Dt, 0) / ρ0 is "
                                 "at most this (1e-3 = 0.1 %)"},
    {"max_iterations", "", "cap of the constant-density solve (IISPH: of its solve)"},
    {"max_divergence_iterations", "", "DFSPH: cap of the divergence-free solve"},
    {"warm_start", "", "start each solve from the last step's stiffness (DFSPH, Bender & Koschier 2017) or "
                       "pressure (IISPH, Ihmsen et al. 2014), scaled by warm_start_factor"},
    {"warm_start_factor", "", "the fraction of the last step's stiffness or pressure a warm start begins with"},
    {"omega", "", "IISPH: relaxation of the Jacobi iteration"},
    {"density_relaxation", "", "DFSPH: factor of each Jacobi increment of the constant-density solve (1: Bender & "
                               "Koschier's; above 1 over-relaxes: fewer iterations, a noisier fluid at rest)"},
    {"dt_min", "s", "lower bound of the CFL time step"},
};

struct PressureSolveParams {
  double density_tolerance = 1e-4;
  double divergence_tolerance = 1e-3;
  int max_iterations = 100;
  int max_divergence_iterations = 100;
  bool warm_start = true;
  double warm_start_factor = 0.5;
  double omega = 0.5;
  double density_relaxation = 1.0;
  double dt_min = 1e-5;

  // Reads the keys present; does not call finish().
  void read_fields(ParamReader& r);
  // The limits above (dt_min against the scene's dt), a ParamError naming the key.
  void validate(const ParamReader& r, const WcsphParams& scene) const;
};

}  // namespace lumiflow::sph
