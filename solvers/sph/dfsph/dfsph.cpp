#include "sph/dfsph/dfsph.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/blowup.h"
#include "core/stopwatch.h"
#include "sph/particles/particle_loops.h"
#include "sph/pressure/incompressible_phases.h"
#include "sph/pressure/pressure_terms.h"

namespace lumiflow::sph {

template <int Dim>
Dfsph<Dim>::Dfsph(const WcsphParams& params, const PressureSolveParams& solve, std::uint64_t seed)
    : SphSolver<Dim>(FluidState<Dim>::from_scene(params, seed)), q_(solve) {
  dt_ = s_.p.dt;
  s_.refuse_periodic_axes("dfsph");
}

template <int Dim>
Dfsph<Dim>::Dfsph(const WcsphParams& params, const PressureSolveParams& solve, std::vector<V> x, std::vector<V> v)
    : SphSolver<Dim>(FluidState<Dim>(resolve_geometry(params), std::move(x), std::move(v))), q_(solve) {
  dt_ = s_.p.dt;
  s_.refuse_periodic_axes("dfsph");
}

template <int Dim>
std::vector<std::pair<std::string, double>> Dfsph<Dim>::phase_times() const {
  std::vector<std::pair<std::string, double>> out;
  for (int ph = 0; ph < kPhaseCount; ++ph)
    out.emplace_back(kPhaseNames[static_cast<std::size_t>(ph)], phase_seconds_[static_cast<std::size_t>(ph)]);
  return out;
}

// Bender & Koschier 2017: the simulation loop.
template <int Dim>
void Dfsph<Dim>::step() {
  if (!initialised_) update_density();  // neighbours, ρ_i, α_i of the initial state
  compute_non_pressure_accelerations();  // a_i = g + viscosity
  choose_time_step();                    // CFL
  predict_velocities();                  // v*_i = v_i + dt a_i
  correct_density_error();               // constant-density solver, ρ* → ρ0
  advance_positions();                   // x_i += dt v*_i, checks, walls
  find_neighbours();                     // uniform grid, counting sort
  compute_density();                     // Eq. (17), with the pair gradients ∇W_ij
  compute_factors();                     // the factors α_i
  correct_divergence_error();            // divergence-free solver, Dρ/Dt → 0; v = v*
  time_ += dt_;
  ++steps_;
}

template <int Dim>
void Dfsph<Dim>::update_density() {
  find_neighbours();
  compute_density();
  compute_factors();
  initialised_ = true;
}

template <int Dim>
void Dfsph<Dim>::find_neighbours() {
  ScopedTimer t(phase_seconds_[kNeighbours]);
  if (s_.p.reorder_every > 0 && steps_ % s_.p.reorder_every == 0) s_.reorder_particles();
  s_.find_neighbours();
}

// Eq. (17), in one pass over the rows with the pair gradients ∇W_ij and the sums of the
// factors' denominators (PairGradients::build).
template <int Dim>
void Dfsph<Dim>::compute_density() {
  ScopedTimer t(phase_seconds_[kDensity]);
  grads_.build(s_, steps_, factor_);
}

// The factor α_i = ρ_i / (|Σ_j m ∇W_ij|² + Σ_j |m ∇W_ij|²), wall particles in the first sum;
// kept as factor_i = α_i / ρ_i (0 for a particle without neighbours: nothing to push). factor_
// holds the denominators of compute_density on entry.
template <int Dim>
void Dfsph<Dim>::compute_factors() {
  ScopedTimer t(phase_seconds_[kDensity]);
  const std::size_t n = s_.fluid.size();
  kappa_.resize(n, 0.0);
  kappa_v_.resize(n, 0.0);
  source_.resize(n);
  k_over_rho_.resize(n);
  const double small = 1e-12 * s_.p.rho0 * s_.p.rho0 / (s_.p.h * s_.p.h);
  double* f = factor_.data();
  for_each_chunk(n, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      const double d = f[i];
      f[i] = d > small ? 1.0 / d : 0.0;
    }
  });
}

template <int Dim>
void Dfsph<Dim>::compute_non_pressure_accelerations() {
  ScopedTimer t(phase_seconds_[kNonPressure]);
  sph::compute_non_pressure_accelerations(s_, steps_);
}

template <int Dim>
void Dfsph<Dim>::choose_time_step() {
  ScopedTimer t(phase_seconds_[kNonPressure]);
  dt_ = incompressible_time_step(s_, q_);
}

template <int Dim>
void Dfsph<Dim>::predict_velocities() {
  ScopedTimer t(phase_seconds_[kNonPressure]);
  const double dt = dt_;
  V* v = s_.fluid.v.data();
  const V* a = s_.fluid.a.data();
  for_each_chunk(s_.fluid.size(), [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) v[i] = v[i] + a[i] * dt;
  });
}

template <int Dim>
template <class Source>
double Dfsph<Dim>::evaluate_sources(const Source& source) {
  const std::size_t n = s_.fluid.size();
  std::vector<double> sums(chunk_count(n), 0.0);
  double* out = source_.data();
  for_each_chunk(n, [&](std::size_t b, std::size_t e) {
    double sum = 0.0;
    for (std::size_t i = b; i < e; ++i) {
      out[i] = source(i);
      sum += std::max(out[i], 0.0);
    }
    sums[b / chunk_size(n)] = sum;
  });
  double total = 0.0;
  for (double c : sums) total += c;
  return total;
}

template <int Dim>
void Dfsph<Dim>::apply_pressure_velocities() {
  const PressureTerms<Dim> terms(s_, grads_);
  const double dt = dt_;
  const double* k = k_over_rho_.data();
  V* v = s_.fluid.v.data();
  for_each_chunk(s_.fluid.size(), [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) v[i] = v[i] + terms.pressure_acceleration(i, k) * dt;
  });
}

// The loop of both solvers: evaluate the source (ρ*_i − ρ0, or Dρ_i/Dt) from the current
// velocities, stop when the mean of its positive part is within the tolerance (or at the cap),
// else add the Jacobi stiffness max(source_i, 0) · k_scale · α_i to κ_i and correct the
// velocities by it. (A signed source that lets κ fall again diverged: the unrelaxed Jacobi
// iteration of this system is stable only while it moves one way.)
// The velocity pass reads the neighbours' κ_j of the same iteration, so every κ_i is formed
// before any velocity changes (two passes per iteration).
template <int Dim>
template <class Source>
int Dfsph<Dim>::jacobi_solve(const char* phase, const Source& source, double error_scale, double k_scale,
                             double relaxation, double tolerance, int cap, std::vector<double>& kappa,
                             double& error) {
  const std::size_t n = s_.fluid.size();
  const double inv_n = 1.0 / static_cast<double>(n);
  // A fraction of the last step's stiffness (warm_start_factor, default half): the iterations
  // only add stiffness (the source counts compression only), so a warm start that overshoots
  // cannot be taken back within the step. On the 2D hydrostatic tank of
  // tests/sph/incompressible_test.cpp the full stiffness kept the column sloshing (0.5 J after
  // 1.2 s under the settling drag), 0.9 of it left 0.15 J, half of it settles (1e-4 J) in 30
  // iterations a step against 68 without warm start. (The solve stops at a mean tolerance on
  // compression, so a carried-over excess that expands the fluid is never seen: a full warm
  // start integrates the density error without damping; IISPH's signed update does the same.)
  // The cost of the half: each step rebuilds half of the hydrostatic pressure, and the
  // iterations grow with the column's depth in layers (docs/performance.md#sph-incompressible).
  const double warm_factor = q_.warm_start_factor;
  const double* rho = s_.fluid.rho.data();
  double* k = k_over_rho_.data();
  double* kap = kappa.data();
  error = error_scale * evaluate_sources(source) * inv_n;
  if (q_.warm_start) {
    // The last step's stiffness where the particle is compressed now (kappa holds it, in this
    // step's units), times warm_factor (above).
    for_each_chunk(n, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) {
        kap[i] = source_[i] > 0.0 ? warm_factor * kap[i] : 0.0;
        k[i] = kap[i] / rho[i];
      }
    });
    apply_pressure_velocities();
    error = error_scale * evaluate_sources(source) * inv_n;
  } else {
    std::fill(kappa.begin(), kappa.end(), 0.0);
  }
  int it = 0;
  while (true) {
    if (!std::isfinite(error))
      throw BlowUpError(steps_, phase, fmt::format("non-finite mean density error after {} iterations", it));
    if (error <= tolerance) break;
    if (it == cap) {
      this->record_unconverged(phase, it, error, tolerance);
      break;
    }
    const double* f = factor_.data();
    for_each_chunk(n, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) {
        k[i] = std::max(source_[i], 0.0) * f[i] * k_scale * relaxation;
        kap[i] += k[i] * rho[i];
      }
    });
    apply_pressure_velocities();
    ++it;
    error = error_scale * evaluate_sources(source) * inv_n;
  }
  return it;
}

// The constant-density solver: ρ*_i = ρ_i + dt Dρ_i/Dt(v*) towards ρ0; κ_i = (ρ*_i − ρ0)/dt² α_i
// (times density_relaxation: the diagonal α_i underestimates the response of the smooth,
// hydrostatic mode, in which all neighbours push together, so over-relaxing it cuts the
// iterations; a fluid at rest gets noisier, docs/performance.md#sph-incompressible);
// error = mean max(ρ*_i − ρ0, 0) / ρ0.
template <int Dim>
void Dfsph<Dim>::correct_density_error() {
  ScopedTimer t(phase_seconds_[kDensitySolve]);
  const PressureTerms<Dim> terms(s_, grads_);
  const double dt = dt_, rho0 = s_.p.rho0;
  const double* rho = s_.fluid.rho.data();
  const V* v = s_.fluid.v.data();
  auto source = [&](std::size_t i) { return rho[i] + dt * terms.density_rate(i, v) - rho0; };
  stats_.density_iterations = jacobi_solve("density_solve", source, 1.0 / rho0, 1.0 / (dt * dt), q_.density_relaxation,
                                           q_.density_tolerance, q_.max_iterations, kappa_, stats_.density_error);
}

template <int Dim>
void Dfsph<Dim>::advance_positions() {
  ScopedTimer t(phase_seconds_[kIntegrate]);
  sph::advance_positions(s_, dt_, steps_);
}

// The divergence-free solver: Dρ_i/Dt(v) towards 0; κ^v_i = Dρ_i/Dt / dt α_i;
// error = dt mean max(Dρ_i/Dt, 0) / ρ0. The stiffness is kept × dt (an impulse) for the warm
// start of the next step, whose dt may differ. Then the pressure of the step.
template <int Dim>
void Dfsph<Dim>::correct_divergence_error() {
  ScopedTimer t(phase_seconds_[kDivergenceSolve]);
  const PressureTerms<Dim> terms(s_, grads_);
  const double dt = dt_, rho0 = s_.p.rho0;
  const V* v = s_.fluid.v.data();
  auto source = [&](std::size_t i) { return terms.density_rate(i, v); };
  const double warm = dt_last_divergence_ > 0 ? 1.0 / dt : 0.0;
  for (double& k : kappa_v_) k *= warm;
  stats_.divergence_iterations = jacobi_solve("divergence_solve", source, dt / rho0, 1.0 / dt, 1.0,
                                              q_.divergence_tolerance, q_.max_divergence_iterations, kappa_v_,
                                              stats_.divergence_error);
  // Pressure of the step before κ^v becomes an impulse.
  const std::size_t n = s_.fluid.size();
  for_each_chunk(n, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) s_.fluid.p[i] = s_.fluid.rho[i] * (kappa_[i] + kappa_v_[i]);
  });
  for (double& k : kappa_v_) k *= dt;
  dt_last_divergence_ = dt;
}

template <int Dim>
double Dfsph<Dim>::divergence_error(double dt) const {
  const PressureTerms<Dim> terms(s_, grads_);
  const V* v = s_.fluid.v.data();
  const std::size_t n = s_.fluid.size();
  std::vector<double> sums(chunk_count(n), 0.0);
  for_each_chunk(n, [&](std::size_t b, std::size_t e) {
    double sum = 0.0;
    for (std::size_t i = b; i < e; ++i) sum += std::max(terms.density_rate(i, v), 0.0);
    sums[b / chunk_size(n)] = sum;
  });
  double total = 0.0;
  for (double c : sums) total += c;
  return dt * total / static_cast<double>(n) / s_.p.rho0;
}

template class Dfsph<2>;
template class Dfsph<3>;

}  // namespace lumiflow::sph
