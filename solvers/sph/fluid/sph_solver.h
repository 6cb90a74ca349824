// The interface of the SPH pressure solvers (WCSPH, DFSPH, IISPH), which the drivers run
// through one table: a solver owns the shared FluidState (fluid_state.h) and advances it by
// step(); the diagnostics of the state are the same for every solver.
#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "sph/fluid/fluid_state.h"

namespace lumiflow::sph {

// The iterative pressure solve of the last step (DFSPH, IISPH; zero for WCSPH). Errors are
// fractions of ρ0: the mean predicted compression after the constant-density solve, and the
// mean density change over one step that the divergence left (DFSPH) after its solve.
struct PressureSolveStats {
  int density_iterations = 0, divergence_iterations = 0;
  double density_error = 0.0, divergence_error = 0.0;
};

// The first solve of a run that stopped at its iteration cap above its tolerance.
struct UnconvergedSolve {
  std::int64_t step = -1;  // −1: none
  std::string phase;       // "density_solve" or "divergence_solve"
  int iterations = 0;
  double error = 0.0, tolerance = 0.0;
};

template <int Dim>
class SphSolver {
 public:
  using V = Vec<Dim>;
  virtual ~SphSolver() = default;

  virtual void step() = 0;
  // Runs only the neighbour and density passes (and what the solver derives from the density
  // at once: WCSPH's pressure): tests, initial diagnostics.
  virtual void update_density() = 0;
  // Seconds spent in each phase since construction (not deterministic: timing only).
  virtual std::vector<std::pair<std::string, double>> phase_times() const = 0;
  virtual PressureSolveStats last_solve() const { return {}; }
  // Steps whose density or divergence solve stopped at its cap, and the first of them.
  std::int64_t unconverged_solves() const { return unconverged_solves_; }
  const UnconvergedSolve& first_unconverged() const { return first_unconverged_; }

  const FluidState<Dim>& state() const { return s_; }
  const ParticleSet<Dim>& fluid() const { return s_.fluid; }
  ParticleSet<Dim>& fluid() { return s_.fluid; }
  const BoundaryParticles<Dim>& boundary() const { return s_.boundary; }
  const NeighborList& neighbours() const { return s_.nbr; }
  const WcsphParams& params() const { return s_.p; }
  // The settling drag may be switched off during a run (hydrostatic tests).
  void set_damping(double rate) { s_.p.damping = rate; }
  double time() const { return time_; }
  std::int64_t steps() const { return steps_; }
  double last_dt() const { return dt_; }
  int up_axis() const { return s_.up_axis; }
  std::int64_t wall_clamps() const { return s_.wall_clamps; }

  double kinetic_energy() const { return s_.kinetic_energy(); }
  V momentum() const { return s_.momentum(); }
  double mean_density_error() const { return s_.mean_density_error(); }
  double mean_compression() const { return s_.mean_compression(); }
  double max_density_ratio() const { return s_.max_density_ratio(); }
  double min_pair_distance() const { return s_.min_pair_distance(); }
  double max_height() const { return s_.max_height(); }

 protected:
  explicit SphSolver(FluidState<Dim> s) : s_(std::move(s)) {}
  void record_unconverged(const std::string& phase, int iterations, double error, double tolerance) {
    if (unconverged_solves_++ == 0) first_unconverged_ = {steps_, phase, iterations, error, tolerance};
  }

  FluidState<Dim> s_;
  double time_ = 0.0, dt_ = 0.0;
  std::int64_t steps_ = 0;
  std::int64_t unconverged_solves_ = 0;
  UnconvergedSolve first_unconverged_;
};

}  // namespace lumiflow::sph
