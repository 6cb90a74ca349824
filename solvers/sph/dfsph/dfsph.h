// Divergence-free SPH (Bender & Koschier 2015, "Divergence-free smoothed particle
// hydrodynamics"; 2017, "Divergence-free SPH for incompressible and viscous fluids", TVCG),
// dimension-generic, on the shared FluidState (scene, neighbours, density, walls, checks).
//
// Parameters: the scene and physics keys of WcsphParams (wcsph/wcsph_params.h) and the solver
// keys of PressureSolveParams (pressure/pressure_solve_params.h, which documents them).
//
// One step, Bender & Koschier 2017, the simulation loop in its order (the first step begins with the
// neighbours, densities and factors of the initial state):
//   compute_non_pressure_accelerations  gravity, viscosity (pressure/incompressible_phases.h)
//   choose_time_step                    CFL on the velocity
//   predict_velocities                  v* = v + dt a
//   correct_density_error               constant-density solver
//   advance_positions                   x ← x + dt v*, blow-up checks, walls
//   find_neighbours                     uniform grid, counting sort
//   compute_density, compute_factors    ρ_i (seed Eq. (17)) with the pair gradients ∇W_ij in one
//                                       pass over the rows, α_i
//   correct_divergence_error            divergence-free solver; v = v*
//
// The solves (constant-density, divergence-free) are Jacobi iterations on the stiffness κ_i,
// with the pressure terms of pressure/pressure_terms.h. The source terms count compression only (a free-surface
// particle with ρ* < ρ0 or Dρ/Dt < 0 gets none), as the errors the tolerances bound. With
// warm_start each solve begins with the stiffness of the last step, times warm_start_factor
// (default a half), and zero
// where the particle is not compressed now (a stale κ would otherwise push it apart; why half:
// dfsph.cpp, jacobi_solve). density_relaxation (default 1, the paper's) scales the
// constant-density solve's Jacobi increments (dfsph.cpp, correct_density_error).
// fluid().p keeps the pressure of the step, p_i = ρ_i (κ_i + κ^v_i): each κ is the p/ρ of an
// acceleration −Σ_j m (κ_i/ρ_i + κ_j/ρ_j) ∇W_ij applied over the step, the form of
// seed Eq. (20) with p/ρ² = κ/ρ.
//
// A blow-up is a BlowUpError(step, phase, cause): a non-finite density in "density", a
// non-finite acceleration in "non_pressure_forces", a non-finite solver error in
// "density_solve" or "divergence_solve", the checks of the integrated state in "integrate".
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "sph/fluid/sph_solver.h"
#include "sph/pressure/pressure_solve_params.h"
#include "sph/pressure/pressure_terms.h"

namespace lumiflow::sph {

template <int Dim>
class Dfsph : public SphSolver<Dim> {
 public:
  using V = Vec<Dim>;
  enum Phase { kNeighbours, kDensity, kNonPressure, kDensitySolve, kIntegrate, kDivergenceSolve, kPhaseCount };
  static constexpr std::array<const char*, kPhaseCount> kPhaseNames = {
      "neighbours", "density", "non_pressure_forces", "density_solve", "integrate", "divergence_solve"};

  // The scene of `params`, its jitter from `seed`; both parameter sets validated before.
  Dfsph(const WcsphParams& params, const PressureSolveParams& solve, std::uint64_t seed);
  // Explicit particles (tests).
  Dfsph(const WcsphParams& params, const PressureSolveParams& solve, std::vector<V> x, std::vector<V> v);

  void step() override;
  // Neighbours, densities and factors α_i of the current positions.
  void update_density() override;
  std::vector<std::pair<std::string, double>> phase_times() const override;
  PressureSolveStats last_solve() const override { return stats_; }
  const PressureSolveParams& solve_params() const { return q_; }

  // Mean density change over one step the current velocities cause, dt · mean_i max(Dρ_i/Dt,
  // 0) / ρ0 (the divergence-free solve's error, with the neighbours of the last density pass).
  double divergence_error(double dt) const;

 private:
  using SphSolver<Dim>::s_;
  using SphSolver<Dim>::dt_;
  using SphSolver<Dim>::time_;
  using SphSolver<Dim>::steps_;

  void find_neighbours();
  void compute_density();
  void compute_factors();
  void compute_non_pressure_accelerations();
  void choose_time_step();
  void predict_velocities();
  void correct_density_error();
  void advance_positions();
  void correct_divergence_error();

  // One Jacobi solve (the divergence-free and the constant-density solver): `source(i)` the compression of particle i (≥ 0, from
  // the current velocities), error = error_scale × the mean source. Each iteration adds
  // κ_i/ρ_i = source_i · factor_i · k_scale · relaxation and applies v += dt a_p(κ/ρ). `kappa`
  // holds the warm start on entry (zero: none) and the total κ on exit. Returns the iterations.
  template <class Source>
  int jacobi_solve(const char* phase, const Source& source, double error_scale, double k_scale, double relaxation,
                   double tolerance, int cap, std::vector<double>& kappa, double& error);
  // Adds dt a_p(k_over_rho_) to the velocities (the pressure terms of the solves).
  void apply_pressure_velocities();
  // source_[i] = source(i) for every particle; returns their sum (chunk sums in chunk order).
  template <class Source>
  double evaluate_sources(const Source& source);

  PressureSolveParams q_;
  PairGradients<Dim> grads_;  // ∇W of every row entry, formed with the density after each search
  std::vector<double> factor_;   // 1 / (|Σ m∇W|² + Σ |m∇W|²); α_i = ρ_i × this
  std::vector<double> kappa_;    // density solve: total κ_i of the last step (an acceleration)
  std::vector<double> kappa_v_;  // divergence solve: total κ^v_i of the last step × its dt
  std::vector<double> source_, k_over_rho_;  // per-iteration work arrays
  double dt_last_divergence_ = 0.0;
  bool initialised_ = false;
  PressureSolveStats stats_;
  std::array<double, kPhaseCount> phase_seconds_{};
};

extern template class Dfsph<2>;
extern template class Dfsph<3>;

}  // namespace lumiflow::sph
