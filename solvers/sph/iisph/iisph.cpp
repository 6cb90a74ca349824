#include "sph/iisph/iisph.h"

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
Iisph<Dim>::Iisph(const WcsphParams& params, const PressureSolveParams& solve, std::uint64_t seed)
    : SphSolver<Dim>(FluidState<Dim>::from_scene(params, seed)), q_(solve) {
  dt_ = s_.p.dt;
  s_.refuse_periodic_axes("iisph");
}

template <int Dim>
Iisph<Dim>::Iisph(const WcsphParams& params, const PressureSolveParams& solve, std::vector<V> x, std::vector<V> v)
    : SphSolver<Dim>(FluidState<Dim>(resolve_geometry(params), std::move(x), std::move(v))), q_(solve) {
  dt_ = s_.p.dt;
  s_.refuse_periodic_axes("iisph");
}

template <int Dim>
std::vector<std::pair<std::string, double>> Iisph<Dim>::phase_times() const {
  std::vector<std::pair<std::string, double>> out;
  for (int ph = 0; ph < kPhaseCount; ++ph)
    out.emplace_back(kPhaseNames[static_cast<std::size_t>(ph)], phase_seconds_[static_cast<std::size_t>(ph)]);
  return out;
}

// Ihmsen et al. 2014, Algorithm 1.
template <int Dim>
void Iisph<Dim>::step() {
  find_neighbours();                     // neighbours of x(t)
  compute_density();                     // ρ_i(t), Eq. (17)
  compute_non_pressure_accelerations();  // a_i = g + viscosity
  choose_time_step();                    // CFL
  predict_advection();                   // v_adv, ρ_adv, a_ii, p⁰
  solve_pressure();                      // relaxed Jacobi
  integrate();                           // v = v_adv + dt a_p, x += dt v, checks, walls
  time_ += dt_;
  ++steps_;
}

template <int Dim>
void Iisph<Dim>::update_density() {
  find_neighbours();
  compute_density();
}

template <int Dim>
void Iisph<Dim>::find_neighbours() {
  ScopedTimer t(phase_seconds_[kNeighbours]);
  if (s_.p.reorder_every > 0 && steps_ % s_.p.reorder_every == 0) s_.reorder_particles();
  s_.find_neighbours();
}

// Eq. (17), in one pass over the rows with the pair gradients ∇W_ij and the sums of a_ii
// (PairGradients::build).
template <int Dim>
void Iisph<Dim>::compute_density() {
  ScopedTimer t(phase_seconds_[kDensity]);
  grads_.build(s_, steps_, denominator_);
}

template <int Dim>
void Iisph<Dim>::compute_non_pressure_accelerations() {
  ScopedTimer t(phase_seconds_[kNonPressure]);
  sph::compute_non_pressure_accelerations(s_, steps_);
}

template <int Dim>
void Iisph<Dim>::choose_time_step() {
  ScopedTimer t(phase_seconds_[kNonPressure]);
  dt_ = incompressible_time_step(s_, q_);
}

// v_adv = v + dt a, kept in fluid().v; then per particle ρ_adv = ρ_i + dt Dρ_i/Dt(v_adv)
// the diagonal a_ii = −dt²/ρ_i² × (|Σ m∇W|² + Σ |m∇W|²) of the pressure system and the
// initial pressure (half the last step's, Ihmsen et al. 2014).
template <int Dim>
void Iisph<Dim>::predict_advection() {
  ScopedTimer t(phase_seconds_[kAdvection]);
  const std::size_t n = s_.fluid.size();
  rho_adv_.resize(n);
  a_ii_.resize(n);
  p_rho2_.resize(n);
  p_next_.resize(n);
  a_p_.resize(n);
  const double dt = dt_;
  V* v = s_.fluid.v.data();
  const V* a = s_.fluid.a.data();
  for_each_chunk(n, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) v[i] = v[i] + a[i] * dt;
  });
  const PressureTerms<Dim> terms(s_, grads_);
  const double* rho = s_.fluid.rho.data();
  double* p = s_.fluid.p.data();
  const double warm = q_.warm_start ? q_.warm_start_factor : 0.0;
  for_each_chunk(n, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      rho_adv_[i] = rho[i] + dt * terms.density_rate(i, v);
      a_ii_[i] = -dt * dt / (rho[i] * rho[i]) * denominator_[i];
      p[i] *= warm;
    }
  });
}

// Each iteration: a_p from the current pressures (one pass over the rows), then per particle
// (A p)_i = dt² Dρ_i/Dt(a_p), its predicted compression, and the relaxed Jacobi update
// (second pass). The mean compression is that of the current pressures; the loop stops before
// the update once it is within the tolerance, so a_p is the accepted pressures' acceleration.
template <int Dim>
void Iisph<Dim>::solve_pressure() {
  ScopedTimer t(phase_seconds_[kPressureSolve]);
  const std::size_t n = s_.fluid.size();
  const PressureTerms<Dim> terms(s_, grads_);
  const double dt2 = dt_ * dt_, rho0 = s_.p.rho0, omega = q_.omega;
  const double* rho = s_.fluid.rho.data();
  double* p = s_.fluid.p.data();
  double* k = p_rho2_.data();
  V* ap = a_p_.data();
  std::vector<double> sums(chunk_count(n), 0.0);
  int it = 0;
  while (true) {
    for_each_chunk(n, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) k[i] = p[i] / (rho[i] * rho[i]);
    });
    for_each_chunk(n, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) ap[i] = terms.pressure_acceleration(i, k);
    });
    for_each_chunk(n, [&](std::size_t b, std::size_t e) {
      double sum = 0.0;
      for (std::size_t i = b; i < e; ++i) {
        const double Ap = dt2 * terms.density_rate(i, ap);
        sum += std::max(rho_adv_[i] + Ap - rho0, 0.0);
        const double aii = a_ii_[i];
        p_next_[i] = aii < 0.0 ? std::max(0.0, p[i] + omega * (rho0 - rho_adv_[i] - Ap) / aii) : 0.0;
      }
      sums[b / chunk_size(n)] = sum;
    });
    double total = 0.0;
    for (double c : sums) total += c;
    const double error = total / static_cast<double>(n) / rho0;
    stats_.density_error = error;
    if (!std::isfinite(error))
      throw BlowUpError(steps_, "pressure_solve", fmt::format("non-finite mean density error after {} iterations", it));
    if (error <= q_.density_tolerance) break;
    if (it == q_.max_iterations) {
      this->record_unconverged("pressure_solve", it, error, q_.density_tolerance);
      break;
    }
    std::copy(p_next_.begin(), p_next_.end(), p);
    ++it;
  }
  stats_.density_iterations = it;
}

template <int Dim>
void Iisph<Dim>::integrate() {
  ScopedTimer t(phase_seconds_[kIntegrate]);
  const double dt = dt_;
  V* v = s_.fluid.v.data();
  const V* ap = a_p_.data();
  for_each_chunk(s_.fluid.size(), [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) v[i] = v[i] + ap[i] * dt;
  });
  sph::advance_positions(s_, dt_, steps_);
}

template class Iisph<2>;
template class Iisph<3>;

}  // namespace lumiflow::sph
