#include "sph/wcsph/wcsph.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/blowup.h"
#include "core/parallel.h"
#include "core/stopwatch.h"
#include "sph/particles/particle_loops.h"
#include "sph/scene/fluid_blocks.h"
#include "sph/wcsph/integrate_rules.h"

namespace lumiflow::sph {
namespace {

template <int Dim>
Vec<Dim> to_vec(const std::vector<double>& v) {
  if (static_cast<int>(v.size()) != Dim) throw std::invalid_argument("sph: vector of the wrong dimension");
  Vec<Dim> out;
  for (int a = 0; a < Dim; ++a) out[a] = v[static_cast<std::size_t>(a)];
  return out;
}

// The passes of a step run over the chunks of the neighbour rows (particle_chunk), owner first
// (particle_loops.h): f(b, e) for each chunk [b, e) of the n particles.
std::size_t chunk_size(std::size_t n) { return static_cast<std::size_t>(particle_chunk(static_cast<std::ptrdiff_t>(n))); }
std::size_t chunk_count(std::size_t n) { return (n + chunk_size(n) - 1) / chunk_size(n); }
template <class F>
void for_each_chunk(std::size_t n, F&& f) {
  for_each_particle_chunk(static_cast<std::ptrdiff_t>(n), particle_chunk(static_cast<std::ptrdiff_t>(n)),
                          [&](std::ptrdiff_t, std::ptrdiff_t b, std::ptrdiff_t e) {
                            f(static_cast<std::size_t>(b), static_cast<std::size_t>(e));
                          });
}

// A number for blow-up messages: 6 significant digits.
std::string num(double x) { return fmt::format("{:.6g}", x); }

// Per-chunk flags of a pass, OR-ed in chunk order after it (a check, never a result).
bool any_set(const std::vector<std::uint8_t>& flags) {
  return std::find(flags.begin(), flags.end(), std::uint8_t{1}) != flags.end();
}

}  // namespace

template <int Dim>
double lattice_kernel_sum(const Kernel<Dim>& w, double spacing) {
  const int n = static_cast<int>(std::ceil(w.h() / spacing)) + 1;
  double sum = 0.0;
  std::array<int, Dim> i{};
  for (int a = 0; a < Dim; ++a) i[a] = -n;
  while (true) {
    double r2 = 0.0;
    for (int a = 0; a < Dim; ++a) r2 += (i[a] * spacing) * (i[a] * spacing);
    sum += w.value(std::sqrt(r2));
    int a = 0;
    while (a < Dim && ++i[a] > n) i[a++] = -n;
    if (a == Dim) break;
  }
  return sum;
}

template <int Dim>
Wcsph<Dim>::Wcsph(const WcsphParams& params, std::uint64_t seed) : p_(resolve_geometry(params)) {
  std::vector<V> x, v;
  for (const FluidBlock& b : p_.blocks) {
    sample_block<Dim>(to_vec<Dim>(b.lo), to_vec<Dim>(b.hi), p_.spacing, p_.jitter, seed, x);
    v.resize(x.size(), b.velocity.empty() ? V{} : to_vec<Dim>(b.velocity));
  }
  init(std::move(x), std::move(v));
}

template <int Dim>
Wcsph<Dim>::Wcsph(const WcsphParams& params, std::vector<V> x, std::vector<V> v) : p_(resolve_geometry(params)) {
  init(std::move(x), std::move(v));
}

template <int Dim>
void Wcsph<Dim>::init(std::vector<V> x, std::vector<V> v) {
  if (p_.dim != Dim) throw std::invalid_argument("sph: params.dim differs from the solver's dimension");
  if (x.size() != v.size()) throw std::invalid_argument("sph: positions and velocities differ in count");
  box_lo_ = to_vec<Dim>(p_.box_lo);
  box_hi_ = to_vec<Dim>(p_.box_hi);
  gravity_ = to_vec<Dim>(p_.gravity);
  for (int a = 0; a < Dim; ++a)
    if (std::abs(gravity_[a]) > std::abs(gravity_[up_axis_])) up_axis_ = a;

  w_density_ = Kernel<Dim>(p_.density_kernel, p_.h, p_.kernel_constants);
  w_pressure_ = Kernel<Dim>(p_.pressure_kernel, p_.h, p_.kernel_constants);
  w_viscosity_ = Kernel<Dim>(p_.viscosity_kernel, p_.h, p_.kernel_constants);
  eos_.rho0 = p_.rho0;
  eos_.gamma = p_.gamma;
  eos_.B = p_.pressure_b();
  eos_.clamp_negative = p_.clamp_negative_pressure;

  const std::size_t n = x.size();
  fluid_.resize(n);
  fluid_.x = std::move(x);
  fluid_.v = std::move(v);
  for (std::size_t i = 0; i < n; ++i) fluid_.id[i] = static_cast<std::uint32_t>(i);
  // Mass rule: the seed's m = ρ0 V (V = spacing^Dim, framework particleVolume), or the mass
  // that gives exactly ρ0 on the interior of the regular lattice.
  fluid_.mass = p_.mass_rule == MassRule::Volume ? p_.rho0 * std::pow(p_.spacing, Dim)
                                                 : p_.rho0 / lattice_kernel_sum(w_density_, p_.spacing);
  std::fill(fluid_.rho.begin(), fluid_.rho.end(), p_.rho0);

  const int layers = p_.walls == WallModel::Particles
                         ? (p_.boundary_layers > 0 ? p_.boundary_layers
                                                   : static_cast<int>(std::ceil(p_.h / p_.spacing - 1e-9)))
                         : 0;
  margin_ = p_.h + layers * p_.spacing;
  grid_lo_ = box_lo_ - V(margin_);
  grid_hi_ = box_hi_ + V(margin_);
  if (p_.walls == WallModel::Particles) {
    boundary_ = sample_box_walls<Dim>(box_lo_, box_hi_, p_.spacing, layers);
    boundary_grid_.build(boundary_.x.data(), boundary_.size(), grid_lo_, grid_hi_, p_.h);
    if (p_.reorder_every > 0) {  // the wall particles in Z-order too (once: they do not move)
      std::vector<V> bx(boundary_.size());
      const std::vector<std::uint32_t> order =
          p_.reorder_order == ReorderOrder::Morton ? boundary_grid_.z_order() : boundary_grid_.sorted_order();
      for (std::size_t k = 0; k < order.size(); ++k) bx[k] = boundary_.x[order[k]];
      boundary_.x = std::move(bx);
      boundary_grid_.build(boundary_.x.data(), boundary_.size(), grid_lo_, grid_hi_, p_.h);
    }
    if (p_.boundary_volume == BoundaryVolume::Akinci) compute_boundary_psi(boundary_, w_density_, p_.rho0, boundary_grid_);
    else boundary_.psi.assign(boundary_.size(), p_.rho0 / lattice_kernel_sum(w_density_, p_.spacing));
  }

  // Runaway kinetic energy: more than kinetic_limit × (initial kinetic energy + the
  // potential energy of a fall over the box height + ½ M c0², the energy scale of the EOS).
  const double total_mass = fluid_.mass * static_cast<double>(n);
  const double fall = length(gravity_) * (box_hi_[up_axis_] - box_lo_[up_axis_]);
  const double c0 = eos_.sound_speed();
  energy_limit_ = p_.kinetic_limit * (kinetic_energy() + total_mass * fall + 0.5 * total_mass * c0 * c0);
  // A non-finite limit would let any energy pass: WcsphParams::validate refuses such
  // parameters, so this only guards direct construction.
  if (!std::isfinite(energy_limit_) || !std::isfinite(fluid_.mass) || !std::isfinite(c0))
    throw std::invalid_argument("sph: the particle mass, speed of sound or blow-up energy limit is not finite (" +
                                num(fluid_.mass) + " kg, " + num(c0) + " m/s, " + num(energy_limit_) + " J)");
  dt_ = p_.dt;
}

// One step, the phases in the order of the seed's algorithm (report §三(三) steps 2–7).
template <int Dim>
void Wcsph<Dim>::step() {
  if (p_.reorder_every > 0 && steps_ % p_.reorder_every == 0) reorder_particles();  // option: memory order
  find_neighbours();        // §三(三)2: the neighbours within h, one list for all passes
  compute_density();        // Eq. (17): ρ_i = Σ_j m W_ij (+ Akinci 2012 Eq. (5) at wall particles)
  compute_pressure();       // Eq. (19): Tait, p = B((ρ/ρ0)^γ − 1)
  compute_accelerations();  // Eqs. (20), (22): pressure and viscosity forces / m, plus gravity
  choose_time_step();       // fixed dt, or CFL (Becker & Teschner 2007 Eq. (8))
  integrate();              // §三(三)7: symplectic Euler, blow-up checks, walls, domain check
  time_ += dt_;
  ++steps_;
}

template <int Dim>
void Wcsph<Dim>::update_density() {
  find_neighbours();
  compute_density();
  compute_pressure();
}

// Option reorder_every: renumbers the fluid particles by their grid cells, the cells in
// Z-order or in the grid's order (memory locality of the neighbour passes; Ihmsen et al. 2011
// sort the particles by a z-index for the same reason). Timed with the neighbour search.
template <int Dim>
void Wcsph<Dim>::reorder_particles() {
  ScopedTimer t(phase_seconds_[kNeighbours]);
  grid_.build_fitted(fluid_.x.data(), fluid_.size(), grid_lo_, grid_hi_, p_.h);
  fluid_.permute(p_.reorder_order == ReorderOrder::Morton ? grid_.z_order() : grid_.sorted_order());
}

// Uniform grid of cell size h, rebuilt by counting sort; neighbour rows shared by density
// and forces (seed §三(三)2 searched the blocks once per pass and copied the particles).
template <int Dim>
void Wcsph<Dim>::find_neighbours() {
  ScopedTimer t(phase_seconds_[kNeighbours]);
  const std::size_t n = fluid_.size();
  // The grid spans the particles' bounding box (never more than the box plus the margin),
  // so that a large container does not cost empty cells.
  grid_.build_fitted(fluid_.x.data(), n, grid_lo_, grid_hi_, p_.h);
  find_neighbors(grid_, fluid_.x.data(), n, p_.h, true, nbr_);
  if (boundary_.size() > 0) find_neighbors(boundary_grid_, fluid_.x.data(), n, p_.h, false, boundary_nbr_);
}

// Eq. (17): ρ_i = Σ_j m W(x_i − x_j) with the density kernel (poly6, Eq. (18) in 2D, (23) in
// 3D), the particle itself included; wall particles add Ψ_b W_ib (Akinci 2012 Eq. (5)).
template <int Dim>
void Wcsph<Dim>::compute_density() {
  ScopedTimer t(phase_seconds_[kDensity]);
  // Local copies and raw pointers: the stores to ρ could alias the members otherwise, and
  // the compiler would reload them in the pair loop.
  const Kernel<Dim> w = w_density_;
  const double m = fluid_.mass, w0 = w.value(0.0);
  const bool walls = boundary_.size() > 0;
  const V* x = fluid_.x.data();
  const V* xb = boundary_.x.data();
  const double* psi = boundary_.psi.data();
  double* rho_out = fluid_.rho.data();
  std::vector<std::uint8_t> bad(chunk_count(fluid_.size()), 0);
  for_each_chunk(fluid_.size(), [&](std::size_t b, std::size_t e) {
    bool chunk_bad = false;
    for (std::size_t i = b; i < e; ++i) {
      const V xi = x[i];
      double sum = w0;
      for (std::uint32_t j : nbr_.row(i)) sum += w.value(length(xi - x[j]));
      double rho = m * sum;
      if (walls)
        for (std::uint32_t k : boundary_nbr_.row(i)) rho += psi[k] * w.value(length(xi - xb[k]));
      rho_out[i] = rho;
      chunk_bad |= !std::isfinite(rho);
    }
    bad[b / chunk_size(fluid_.size())] = chunk_bad;
  });
  if (any_set(bad)) throw BlowUpError(steps_, "density", "non-finite density");
}

// Eq. (19): p = B((ρ/ρ0)^γ − 1), and p/ρ² for Eq. (20).
template <int Dim>
void Wcsph<Dim>::compute_pressure() {
  ScopedTimer t(phase_seconds_[kPressure]);
  const TaitEos eos = eos_;
  const double* rho = fluid_.rho.data();
  double *p_out = fluid_.p.data(), *p_rho2 = fluid_.p_rho2.data();
  std::vector<std::uint8_t> bad(chunk_count(fluid_.size()), 0);
  for_each_chunk(fluid_.size(), [&](std::size_t b, std::size_t e) {
    bool chunk_bad = false;
    for (std::size_t i = b; i < e; ++i) {
      const double p = eos.pressure(rho[i]);
      p_out[i] = p;
      p_rho2[i] = p / (rho[i] * rho[i]);
      chunk_bad |= !std::isfinite(p_rho2[i]);  // (ρ/ρ0)^γ overflows first under a runaway compression
    }
    bad[b / chunk_size(fluid_.size())] = chunk_bad;
  });
  if (any_set(bad)) throw BlowUpError(steps_, "pressure", "non-finite pressure (the Tait pressure (ρ/ρ0)^γ overflowed)");
}

// a_i = g − m Σ_j (p_i/ρ_i² + p_j/ρ_j²) ∇W_ij           Eq. (20) / m, ∇W by (21), (24) or (26)
//       + c Σ_j (v_j − v_i)/ρ_j ∇²W_ij                  Eq. (22) / m, ∇²W by (25) (2D: 40/(πh⁵))
//       − Σ_b Ψ_b 2 p_i/ρ_i² ∇W_ib                       wall particles (Akinci 2012, mirrored)
//       − damping v_i                                    settling drag (off by default)
// with c = μ (seed form) or μ m/ρ_i (Müller 2003 Eq. (14)). Each particle gathers over its
// own row, so the loop writes only a_i (no races, same bits for any thread count); the
// pairwise terms are exactly antisymmetric, so momentum is conserved to round-off.
template <int Dim>
void Wcsph<Dim>::compute_accelerations() {
  ScopedTimer t(phase_seconds_[kAccelerations]);
  const Kernel<Dim> wp = w_pressure_, wv = w_viscosity_;
  const double m = fluid_.mass, damping = p_.damping;
  const bool viscous = p_.viscosity > 0.0;  // skip the ∇²W pass when μ = 0
  const bool seed_form = p_.viscosity_form == ViscosityForm::Seed;
  const double mu = p_.viscosity;
  const bool walls = boundary_.size() > 0;
  const V g = gravity_;
  const V *x = fluid_.x.data(), *v = fluid_.v.data();
  const double *rho = fluid_.rho.data(), *p_rho2 = fluid_.p_rho2.data();
  const V* xb = boundary_.x.data();
  const double* psi = boundary_.psi.data();
  V* a_out = fluid_.a.data();
  std::vector<std::uint8_t> bad(chunk_count(fluid_.size()), 0);
  for_each_chunk(fluid_.size(), [&](std::size_t first, std::size_t last) {
    bool chunk_bad = false;
    for (std::size_t i = first; i < last; ++i) {
      const V xi = x[i], vi = v[i];
      const double pi = p_rho2[i];
      V ap{}, av{};
      for (std::uint32_t j : nbr_.row(i)) {
        const V rij = xi - x[j];
        const double r = length(rij);
        ap -= wp.gradient(rij, r) * (pi + p_rho2[j]);
        if (viscous) av += (v[j] - vi) * (wv.laplacian(r) / rho[j]);
      }
      V a = g + ap * m;
      if (damping > 0) a -= vi * damping;
      if (viscous) a += av * (seed_form ? mu : mu * m / rho[i]);
      if (walls) {
        V ab{};
        for (std::uint32_t b : boundary_nbr_.row(i)) {
          const V rib = xi - xb[b];
          ab -= wp.gradient(rib, length(rib)) * (psi[b] * 2.0 * pi);
        }
        a += ab;
      }
      a_out[i] = a;
      chunk_bad |= !all_finite(a);
    }
    bad[first / chunk_size(fluid_.size())] = chunk_bad;
  });
  if (any_set(bad)) throw BlowUpError(steps_, "accelerations", "non-finite acceleration");
}

// Fixed dt (seed: 0.0016 in 2D, 0.002 in 3D) or the CFL bound dt ≤ λ h / (c0 + v_max)
// (Monaghan 1992; Becker & Teschner 2007 Eq. (8)), never above the given dt.
template <int Dim>
void Wcsph<Dim>::choose_time_step() {
  dt_ = p_.dt;
  if (p_.time_step == TimeStepRule::Fixed) return;
  // Per-chunk maxima (max is exact, so any order gives the same v_max).
  std::vector<double> v2(chunk_count(fluid_.size()), 0.0);
  for_each_chunk(fluid_.size(), [&](std::size_t b, std::size_t e) {
    double m = 0.0;
    for (std::size_t i = b; i < e; ++i) m = std::max(m, length_squared(fluid_.v[i]));
    v2[b / chunk_size(fluid_.size())] = m;
  });
  double v2max = 0.0;
  for (double m : v2) v2max = std::max(v2max, m);
  dt_ = std::min(p_.dt, p_.cfl * p_.h / (eos_.sound_speed() + std::sqrt(v2max)));
}

// The end of the step, one pass over the particles (each is independent here, so the pass
// gives the same state as four separate loops — integrate_in_passes, which the tests compare
// bit for bit; measured on the seed 2D block, bench/sph: 55 µs per step as four passes with
// their reductions, 31 µs as one, on one thread; 68 and 25 µs on two). Per particle:
//
//   advance_symplectic_euler  seed §三(三)7: v ← v + dt a, then x ← x + dt v with the new
//                             velocity; the framework's per-component clamp when max_velocity > 0.
//   state_is_finite,          blow-up checks of the integrated state: NaN, runaway kinetic energy.
//   kinetic_energy_of         They see the state before the walls act, because a clamp wall would
//                             hide an explosion by stopping the particles it throws out (the seed's
//                             "particles fly out"). The energy limit is finite (init); with gravity
//                             1e300 it was not, and the clamped particles piled up at the floor in a
//                             run that ended "normally": validate now bounds gravity and the other scales.
//   Wall::apply               the wall model (boundary/box_walls.h): clamp, framework, or the guard
//                             clamp of the wall particles (counted by wall_clamps()).
//   outside_domain            particles outside the box + margin.
//
// A blow-up stops the run with the step, the phase and the cause (never half-written results),
// in this order: non-finite state, runaway energy, particles out of the domain; all in phase
// "integrate" (the accelerations it integrates were finite: the accelerations pass checks them).
template <int Dim>
void Wcsph<Dim>::integrate() {
  ScopedTimer t(phase_seconds_[kIntegrate]);
  BoxWalls<Dim> walls;
  walls.lo = box_lo_;
  walls.hi = box_hi_;
  walls.eps = p_.wall_eps;
  walls.h = p_.h;
  walls.attenuation = p_.attenuation;
  walls.restitution = p_.restitution;
  const IntegrateTotals totals = dispatch_wall_model(p_.walls, [&]<class Wall>() {
    return integrate_loop_ == IntegrateLoop::Fused ? integrate_fused<Wall>(walls) : integrate_in_passes<Wall>(walls);
  });
  check_integrated_state(totals);
}

template <int Dim>
template <class Wall>
typename Wcsph<Dim>::IntegrateTotals Wcsph<Dim>::integrate_fused(const BoxWalls<Dim>& walls) {
  const double dt = dt_, vmax = p_.max_velocity, half_m = 0.5 * fluid_.mass, margin = margin_;
  const V lo = box_lo_, hi = box_hi_;
  V *xs = fluid_.x.data(), *vs = fluid_.v.data();
  const V* as = fluid_.a.data();
  const double* rho = fluid_.rho.data();
  std::vector<IntegrateTotals> chunks(chunk_count(fluid_.size()));
  for_each_chunk(fluid_.size(), [&](std::size_t first, std::size_t last) {
    IntegrateTotals r;
    for (std::size_t i = first; i < last; ++i) {
      V x = xs[i], v = vs[i];
      advance_symplectic_euler(x, v, as[i], dt, vmax);
      r.bad |= !state_is_finite(x, v, rho[i]);
      r.kinetic += kinetic_energy_of(v, half_m);
      r.clamps += Wall::apply(walls, x, v);
      r.out |= outside_domain(x, lo, hi, margin);
      xs[i] = x;
      vs[i] = v;
    }
    chunks[first / chunk_size(fluid_.size())] = r;
  });
  // Chunk sums in chunk order: the kinetic energy does not depend on the thread count.
  IntegrateTotals all;
  for (const IntegrateTotals& r : chunks) {
    all.kinetic += r.kinetic;
    all.clamps += r.clamps;
    all.bad |= r.bad;
    all.out |= r.out;
  }
  return all;
}

// The same rules as integrate_fused, one plain serial pass each; the kinetic energy summed per
// chunk and then in chunk order, as the fused pass does, so the two give the same bits.
template <int Dim>
template <class Wall>
typename Wcsph<Dim>::IntegrateTotals Wcsph<Dim>::integrate_in_passes(const BoxWalls<Dim>& walls) {
  const std::size_t n = fluid_.size();
  std::vector<V>& x = fluid_.x;
  std::vector<V>& v = fluid_.v;
  IntegrateTotals all;
  for (std::size_t i = 0; i < n; ++i) advance_symplectic_euler(x[i], v[i], fluid_.a[i], dt_, p_.max_velocity);
  std::vector<double> chunk_kinetic(chunk_count(n), 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    all.bad |= !state_is_finite(x[i], v[i], fluid_.rho[i]);
    chunk_kinetic[i / chunk_size(n)] += kinetic_energy_of(v[i], 0.5 * fluid_.mass);
  }
  for (double k : chunk_kinetic) all.kinetic += k;
  for (std::size_t i = 0; i < n; ++i) all.clamps += Wall::apply(walls, x[i], v[i]);
  for (std::size_t i = 0; i < n; ++i) all.out |= outside_domain(x[i], box_lo_, box_hi_, margin_);
  return all;
}

// The blow-up checks of integrate, in their order: non-finite state, runaway energy, particles
// out of the domain.
template <int Dim>
void Wcsph<Dim>::check_integrated_state(const IntegrateTotals& all) {
  if (all.bad) throw BlowUpError(steps_, "integrate", "non-finite position, velocity or density");
  if (!(all.kinetic <= energy_limit_))
    throw BlowUpError(steps_, "integrate", "runaway kinetic energy " + num(all.kinetic) + " J > limit " +
                                               num(energy_limit_) + " J");
  wall_clamps_ += all.clamps;
  if (all.out) {
    // Name the first particle out (serial, only once the run is already lost).
    std::string where;
    for (std::size_t i = 0; i < fluid_.size() && where.empty(); ++i)
      for (int a = 0; a < Dim; ++a)
        if (fluid_.x[i][a] < box_lo_[a] - margin_ || fluid_.x[i][a] > box_hi_[a] + margin_) {
          where = " (particle " + std::to_string(i) + ", axis " + std::to_string(a) + " at " +
                  num(fluid_.x[i][a]) + " m, speed " + num(length(fluid_.v[i])) + " m/s)";
          break;
        }
    throw BlowUpError(steps_, "integrate", "particles left the domain past the walls" + where);
  }
}

template <int Dim>
double Wcsph<Dim>::kinetic_energy() const {
  const double half_m = 0.5 * fluid_.mass;
  return particle_sum<double>(static_cast<std::ptrdiff_t>(fluid_.size()), [&](std::ptrdiff_t i) {
    return half_m * length_squared(fluid_.v[static_cast<std::size_t>(i)]);
  });
}

template <int Dim>
typename Wcsph<Dim>::V Wcsph<Dim>::momentum() const {
  const double m = fluid_.mass;
  return particle_sum<V>(static_cast<std::ptrdiff_t>(fluid_.size()),
                              [&](std::ptrdiff_t i) { return fluid_.v[static_cast<std::size_t>(i)] * m; });
}

template <int Dim>
double Wcsph<Dim>::mean_density_error() const {
  const double n = static_cast<double>(fluid_.size());
  return particle_sum<double>(static_cast<std::ptrdiff_t>(fluid_.size()), [&](std::ptrdiff_t i) {
           return std::abs(fluid_.rho[static_cast<std::size_t>(i)] / p_.rho0 - 1.0);
         }) / n;
}

template <int Dim>
double Wcsph<Dim>::max_density_ratio() const {
  return particle_max<double>(static_cast<std::ptrdiff_t>(fluid_.size()),
                              [&](std::ptrdiff_t i) { return fluid_.rho[static_cast<std::size_t>(i)] / p_.rho0; },
                              -std::numeric_limits<double>::infinity());
}

template <int Dim>
double Wcsph<Dim>::min_pair_distance() const {
  const double neg = particle_max<double>(static_cast<std::ptrdiff_t>(fluid_.size()), [&](std::ptrdiff_t ii) {
    const std::size_t i = static_cast<std::size_t>(ii);
    double m = -p_.h;
    for (std::uint32_t j : nbr_.row(i)) m = std::max(m, -length(fluid_.x[i] - fluid_.x[j]));
    return m;
  }, -p_.h);
  return -neg;
}

template <int Dim>
double Wcsph<Dim>::max_height() const {
  const int ax = up_axis_;
  const double s = gravity_[ax] <= 0 ? 1.0 : -1.0;  // "up" is against gravity
  return s * particle_max<double>(static_cast<std::ptrdiff_t>(fluid_.size()),
                                  [&](std::ptrdiff_t i) { return s * fluid_.x[static_cast<std::size_t>(i)][ax]; },
                                  -std::numeric_limits<double>::infinity());
}

template double lattice_kernel_sum<2>(const Kernel<2>&, double);
template double lattice_kernel_sum<3>(const Kernel<3>&, double);
template class Wcsph<2>;
template class Wcsph<3>;

}  // namespace lumiflow::sph
