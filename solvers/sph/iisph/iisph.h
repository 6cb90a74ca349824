// Implicit incompressible SPH (Ihmsen, Cornelis, Solenthaler, Horvath & Teschner 2014, "Implicit
// incompressible SPH", IEEE TVCG), dimension-generic, on the shared FluidState (scene,
// neighbours, density, walls, checks).
//
// Parameters: the scene and physics keys of WcsphParams (wcsph/wcsph_params.h) and the solver
// keys of PressureSolveParams (pressure/pressure_solve_params.h: density_tolerance,
// max_iterations, warm_start, omega, dt_min).
//
// One step, Ihmsen et al. 2014 Algorithm 1 (procedures predict advection, pressure solve,
// integration):
//   find_neighbours                     uniform grid, counting sort
//   compute_density                     ρ_i(t), seed Eq. (17), with the pair gradients ∇W_ij and
//                                       the sums of a_ii in one pass over the rows
//   compute_non_pressure_accelerations  gravity, viscosity (pressure/incompressible_phases.h)
//   choose_time_step                    CFL on the velocity
//   predict_advection                   v_adv = v + dt a; ρ_adv = ρ_i + dt Dρ_i/Dt(v_adv);
//                                       a_ii = −dt²/ρ_i² (|Σ m∇W|² + Σ |m∇W|²), the diagonal
//                                       of the pressure system; p_i⁰ = 0.5 p_i(t − dt) with warm_start
//   solve_pressure                      relaxed Jacobi, in the form of the pressure
//                                       acceleration: a_p = −Σ_j m (p_i/ρ_i² + p_j/ρ_j²) ∇W_ij
//                                       (pressure/pressure_terms.h), (A p)_i = dt² Dρ_i/Dt(a_p),
//                                       p_i ← max(0, p_i + ω (ρ0 − ρ_adv_i − (A p)_i) / a_ii), until
//                                       mean_i max(ρ_adv_i + (A p)_i − ρ0, 0)/ρ0 ≤ density_tolerance
//   integrate                           v = v_adv + dt a_p, x ← x + dt v, blow-up checks, walls
//
// A blow-up is a BlowUpError(step, phase, cause): "density", "non_pressure_forces",
// "pressure_solve" (a non-finite error), "integrate". fluid().p holds the pressure (Pa).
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
class Iisph : public SphSolver<Dim> {
 public:
  using V = Vec<Dim>;
  enum Phase { kNeighbours, kDensity, kNonPressure, kAdvection, kPressureSolve, kIntegrate, kPhaseCount };
  static constexpr std::array<const char*, kPhaseCount> kPhaseNames = {
      "neighbours", "density", "non_pressure_forces", "predict_advection", "pressure_solve", "integrate"};

  Iisph(const WcsphParams& params, const PressureSolveParams& solve, std::uint64_t seed);
  Iisph(const WcsphParams& params, const PressureSolveParams& solve, std::vector<V> x, std::vector<V> v);

  void step() override;
  void update_density() override;
  std::vector<std::pair<std::string, double>> phase_times() const override;
  PressureSolveStats last_solve() const override { return stats_; }

 private:
  using SphSolver<Dim>::s_;
  using SphSolver<Dim>::dt_;
  using SphSolver<Dim>::time_;
  using SphSolver<Dim>::steps_;

  void find_neighbours();
  void compute_density();
  void compute_non_pressure_accelerations();
  void choose_time_step();
  void predict_advection();
  void solve_pressure();
  void integrate();

  PressureSolveParams q_;
  PairGradients<Dim> grads_;  // ∇W of every row entry, formed with the density after each search
  std::vector<double> rho_adv_, a_ii_, p_rho2_, p_next_;
  std::vector<double> denominator_;  // |Σ m∇W|² + Σ |m∇W|² of each particle (a_ii without −dt²/ρ_i²)
  std::vector<V> a_p_;
  PressureSolveStats stats_;
  std::array<double, kPhaseCount> phase_seconds_{};
};

extern template class Iisph<2>;
extern template class Iisph<3>;

}  // namespace lumiflow::sph
