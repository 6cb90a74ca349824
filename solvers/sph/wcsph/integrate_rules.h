// The per-particle rules of the end of a WCSPH step (Wcsph::integrate), each forced inline so
// that the fused loop over the particles reads as the algorithm and stays one pass:
//   advance_symplectic_euler  seed §三(三)7: v ← v + dt a, then x ← x + dt v (the new velocity)
//   state_is_finite           blow-up check: NaN or infinity in x, v or ρ
//   kinetic_energy_of         ½ m |v|², summed for the runaway-energy check
//   outside_domain            blow-up check: a particle past the box + margin
// The walls between them are in sph/boundary/box_walls.h.
#pragma once
#include <algorithm>
#include <cmath>

#include "core/vec.h"

namespace lumiflow::sph {

// Symplectic Euler (seed §三(三)7; Becker & Teschner 2007 §5):
//   v(t + dt) = v(t) + dt a(t),  x(t + dt) = x(t) + dt v(t + dt),
// with the framework's per-component velocity clamp |v_a| ≤ vmax when vmax > 0.
template <int Dim>
[[gnu::always_inline]] inline void advance_symplectic_euler(Vec<Dim>& x, Vec<Dim>& v, const Vec<Dim>& a, double dt,
                                                            double vmax) {
  v = v + a * dt;
  if (vmax > 0)
    for (int k = 0; k < Dim; ++k) v[k] = std::clamp(v[k], -vmax, vmax);
  x = x + v * dt;
}

template <int Dim>
[[gnu::always_inline]] inline bool state_is_finite(const Vec<Dim>& x, const Vec<Dim>& v, double rho) {
  return all_finite(x) && all_finite(v) && std::isfinite(rho);
}

template <int Dim>
[[gnu::always_inline]] inline double kinetic_energy_of(const Vec<Dim>& v, double half_mass) {
  return half_mass * length_squared(v);
}

// Past the box by more than `margin` on some axis (the particle has left the domain).
template <int Dim>
[[gnu::always_inline]] inline bool outside_domain(const Vec<Dim>& x, const Vec<Dim>& lo, const Vec<Dim>& hi,
                                                  double margin) {
  bool out = false;
  for (int k = 0; k < Dim; ++k) out |= x[k] < lo[k] - margin || x[k] > hi[k] + margin;
  return out;
}

}  // namespace lumiflow::sph
