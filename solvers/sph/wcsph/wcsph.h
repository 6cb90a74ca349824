// Weakly compressible SPH (Becker & Teschner 2007, "Weakly compressible SPH for free surface
// flows"), in the form of the seed report §三(三)–(六), dimension-generic.
//
// Parameters and defaults: see wcsph_params.h (defaults = the seed's 2D block).
//
// One step, in the order of the seed's algorithm (report §三(三) steps 2–7):
//   (reorder_particles     option reorder_every: Z-order renumbering every k steps)
//   find_neighbours        uniform grid, counting sort; one list for all passes
//   compute_density        Eq. (17) with the poly6 kernel (18)/(23) (+ wall particles, Akinci 2012)
//   compute_pressure       Tait, Eq. (19)
//   compute_accelerations  pressure (20) with ∇W (21)/(24)/(26), viscosity (22) with ∇²W (25), gravity
//   choose_time_step       fixed, or CFL dt ≤ λ h / (c0 + v_max) (Becker & Teschner 2007 Eq. (8))
//   integrate              one pass, per particle (they are independent here), the rules of
//                          integrate_rules.h and boundary/box_walls.h:
//                            advance_symplectic_euler: v += dt a, x += dt v_new (§三(三)7)
//                            state_is_finite, kinetic_energy_of: blow-up checks (before the walls act)
//                            the wall rule of `walls`: clamp, framework, or the wall particles' guard
//                            outside_domain: particles outside the box + margin
//                          then BlowUpError for the first failed check, in that order
//
// A blow-up is a BlowUpError(step, phase, cause) of the phase where it shows first: a
// non-finite density, pressure or acceleration in its own pass, the checks of the integrated
// state in "integrate".
//
// Every pass runs over the chunks of the neighbour rows, owner first (particle_loops.h), and
// writes per-particle or per-chunk results only: the same bits for any thread count.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/vec.h"
#include "sph/boundary/akinci2012.h"
#include "sph/boundary/box_walls.h"
#include "sph/eos/tait.h"
#include "sph/kernels/kernel.h"
#include "sph/neighbors/uniform_grid.h"
#include "sph/particles/particle_set.h"
#include "sph/wcsph/wcsph_params.h"

namespace lumiflow::sph {

// Timed phases; "integrate" includes the blow-up checks and the walls (one pass).
enum Phase { kNeighbours, kDensity, kPressure, kAccelerations, kIntegrate, kPhaseCount };
inline constexpr std::array<const char*, kPhaseCount> kPhaseNames = {"neighbours", "density", "pressure",
                                                                      "accelerations", "integrate"};

template <int Dim>
class Wcsph {
 public:
  using V = Vec<Dim>;

  // Builds the scene of `params` (fluid blocks or dam break; wall particles if asked);
  // `seed` drives the jitter. The parameters are checked by WcsphParams::validate before;
  // a dimension mismatch throws std::invalid_argument.
  Wcsph(const WcsphParams& params, std::uint64_t seed);
  // Explicit particles (tests): positions and velocities, the rest from params.
  Wcsph(const WcsphParams& params, std::vector<V> x, std::vector<V> v);

  void step();

  const ParticleSet<Dim>& fluid() const { return fluid_; }
  ParticleSet<Dim>& fluid() { return fluid_; }
  const BoundaryParticles<Dim>& boundary() const { return boundary_; }
  const NeighborList& neighbours() const { return nbr_; }
  const TaitEos& eos() const { return eos_; }
  const WcsphParams& params() const { return p_; }
  // The settling drag may be switched off during a run (hydrostatic tests).
  void set_damping(double rate) { p_.damping = rate; }
  double time() const { return time_; }
  std::int64_t steps() const { return steps_; }
  double last_dt() const { return dt_; }
  // Seconds spent in each phase since construction (not deterministic: timing only).
  const std::array<double, kPhaseCount>& phase_seconds() const { return phase_seconds_; }

  // Diagnostics (deterministic reductions).
  double kinetic_energy() const;
  V momentum() const;
  double mean_density_error() const;  // mean |ρ/ρ0 − 1| of the last density pass
  double max_density_ratio() const;   // max ρ/ρ0
  double min_pair_distance() const;   // over the last neighbour list (h if none)
  double max_height() const;          // highest coordinate against gravity
  int up_axis() const { return up_axis_; }
  // Particle-steps in which a wall clamp acted (the guard of the wall-particle model).
  std::int64_t wall_clamps() const { return wall_clamps_; }

  // Runs only the neighbour and density passes (tests, initial diagnostics).
  void update_density();

  // How integrate() loops: one fused pass (the default, fast), or the rules as separate plain
  // passes over the particles, the readable reference the tests compare bit for bit with it.
  enum class IntegrateLoop { Fused, Passes };
  void set_integrate_loop(IntegrateLoop loop) { integrate_loop_ = loop; }

 private:
  void init(std::vector<V> x, std::vector<V> v);
  void reorder_particles();
  void find_neighbours();
  void compute_density();
  void compute_pressure();
  void compute_accelerations();
  void choose_time_step();
  void integrate();
  // What the end-of-step loop found: the sums and flags of the blow-up checks.
  struct IntegrateTotals {
    double kinetic = 0.0;
    std::int64_t clamps = 0;
    bool bad = false, out = false;
  };
  template <class Wall>
  IntegrateTotals integrate_fused(const BoxWalls<Dim>& walls);
  template <class Wall>
  IntegrateTotals integrate_in_passes(const BoxWalls<Dim>& walls);
  void check_integrated_state(const IntegrateTotals& totals);

  WcsphParams p_;
  ParticleSet<Dim> fluid_;
  BoundaryParticles<Dim> boundary_;
  Kernel<Dim> w_density_, w_pressure_, w_viscosity_;
  TaitEos eos_;
  V box_lo_, box_hi_, grid_lo_, grid_hi_, gravity_;
  double margin_ = 0.0;       // how far outside the box a particle may be before it has "left"
  double energy_limit_ = 0.0;
  int up_axis_ = Dim - 1;
  UniformGrid<Dim> grid_, boundary_grid_;
  NeighborList nbr_, boundary_nbr_;
  double time_ = 0.0, dt_ = 0.0;
  std::int64_t steps_ = 0;
  std::int64_t wall_clamps_ = 0;
  std::array<double, kPhaseCount> phase_seconds_{};
  IntegrateLoop integrate_loop_ = IntegrateLoop::Fused;
};

// The rest density a regular lattice of `spacing` gives with kernel w and mass m = 1:
// Σ_j W(|x_j|) over the (infinite) lattice, the basis of the "lattice" mass rule.
template <int Dim>
double lattice_kernel_sum(const Kernel<Dim>& w, double spacing);

extern template class Wcsph<2>;
extern template class Wcsph<3>;

}  // namespace lumiflow::sph
