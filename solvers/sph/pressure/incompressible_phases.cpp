#include "sph/pressure/incompressible_phases.h"

#include <algorithm>
#include <cmath>

#include "core/blowup.h"
#include "sph/particles/particle_loops.h"
#include "sph/wcsph/integrate_rules.h"

namespace lumiflow::sph {

// a_i = g + c Σ_j (v_j − v_i)/ρ_j ∇²W_ij − damping v_i, with c = μ (seed form) or μ m/ρ_i
// (Müller 2003 Eq. (14)): the viscosity of WCSPH's accelerations pass, without the pressure.
template <int Dim>
void compute_non_pressure_accelerations(FluidState<Dim>& s, std::int64_t step) {
  using V = Vec<Dim>;
  const Kernel<Dim> wv = s.w_viscosity;
  const double m = s.fluid.mass, damping = s.p.damping, mu = s.p.viscosity;
  const bool viscous = mu > 0.0;
  const bool seed_form = s.p.viscosity_form == ViscosityForm::Massless;
  const V g = s.gravity;
  const V *x = s.fluid.x.data(), *v = s.fluid.v.data();
  const double* rho = s.fluid.rho.data();
  V* a_out = s.fluid.a.data();
  const std::size_t n = s.fluid.size();
  std::vector<std::uint8_t> bad(chunk_count(n), 0);
  for_each_chunk(n, [&](std::size_t first, std::size_t last) {
    bool chunk_bad = false;
    for (std::size_t i = first; i < last; ++i) {
      const V xi = x[i], vi = v[i];
      V a = g;
      if (viscous) {
        V av{};
        for (std::uint32_t j : s.nbr.row(i)) av += (v[j] - vi) * (wv.laplacian(length(xi - x[j])) / rho[j]);
        a += av * (seed_form ? mu : mu * m / rho[i]);
      }
      if (damping > 0) a -= vi * damping;
      a_out[i] = a;
      chunk_bad |= !all_finite(a);
    }
    bad[first / chunk_size(n)] = chunk_bad;
  });
  if (any_set(bad)) throw BlowUpError(step, "non_pressure_forces", "non-finite acceleration");
}

template <int Dim>
double incompressible_time_step(const FluidState<Dim>& s, const PressureSolveParams& q) {
  const double dt_max = s.p.dt;
  if (s.p.time_step == TimeStepRule::Fixed) return dt_max;
  const std::size_t n = s.fluid.size();
  // Per-chunk maxima (max is exact, so any order gives the same v_max).
  std::vector<double> v2(chunk_count(n), 0.0);
  for_each_chunk(n, [&](std::size_t b, std::size_t e) {
    double mx = 0.0;
    for (std::size_t i = b; i < e; ++i) mx = std::max(mx, length_squared(s.fluid.v[i] + s.fluid.a[i] * dt_max));
    v2[b / chunk_size(n)] = mx;
  });
  double v2max = 0.0;
  for (double c : v2) v2max = std::max(v2max, c);
  if (!(v2max > 0.0)) return dt_max;
  return std::clamp(s.p.cfl * s.p.spacing / std::sqrt(v2max), q.dt_min, dt_max);
}

template <int Dim>
void advance_positions(FluidState<Dim>& s, double dt, std::int64_t step) {
  using V = Vec<Dim>;
  using Totals = typename FluidState<Dim>::IntegrateTotals;
  const BoxWalls<Dim> walls = s.box_walls();
  const double half_m = 0.5 * s.fluid.mass, margin = s.margin;
  const V lo = s.box_lo, hi = s.box_hi;
  V *xs = s.fluid.x.data(), *vs = s.fluid.v.data();
  const double* rho = s.fluid.rho.data();
  const std::size_t n = s.fluid.size();
  const Totals all = dispatch_wall_model(s.p.walls, [&]<class Wall>() {
    std::vector<Totals> chunks(chunk_count(n));
    for_each_chunk(n, [&](std::size_t first, std::size_t last) {
      Totals r;
      for (std::size_t i = first; i < last; ++i) {
        V x = xs[i], v = vs[i];
        x = x + v * dt;
        r.bad |= !state_is_finite(x, v, rho[i]);
        r.kinetic += kinetic_energy_of(v, half_m);
        r.clamps += Wall::apply(walls, x, v);
        r.out |= outside_domain(x, lo, hi, margin);
        xs[i] = x;
        vs[i] = v;
      }
      chunks[first / chunk_size(n)] = r;
    });
    // Chunk sums in chunk order: the kinetic energy does not depend on the thread count.
    Totals sum;
    for (const Totals& r : chunks) sum += r;
    return sum;
  });
  s.check_integrated_state(all, step);
}

template void compute_non_pressure_accelerations<2>(FluidState<2>&, std::int64_t);
template void compute_non_pressure_accelerations<3>(FluidState<3>&, std::int64_t);
template double incompressible_time_step<2>(const FluidState<2>&, const PressureSolveParams&);
template double incompressible_time_step<3>(const FluidState<3>&, const PressureSolveParams&);
template void advance_positions<2>(FluidState<2>&, double, std::int64_t);
template void advance_positions<3>(FluidState<3>&, double, std::int64_t);

}  // namespace lumiflow::sph
