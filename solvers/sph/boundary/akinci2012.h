// Boundary particles after Akinci et al. 2012, "Versatile rigid-fluid coupling for
// incompressible SPH": static wall particles b whose contribution is weighted by
//   Ψ_b = ρ0 V_b,  V_b = 1 / Σ_k W(x_b − x_k)   (Akinci Eqs. (4)–(5), k over wall particles),
// so that an irregular or thin wall sampling still yields ρ0 next to the wall. The fluid
// density gets + Σ_b Ψ_b W_ib and the pressure force − Σ_b Ψ_b (p_i/ρ_i² + p_i/ρ_i²) ∇W_ib:
// Eq. (20) with the wall's pressure mirrored from the fluid particle (p_b = p_i, ρ_b = ρ_i).
// (Akinci's Eq. (10) has one p_i/ρ_i² term; the mirrored form pushes twice as hard and
// keeps the fluid out of the wall layers at low stiffness.)
#pragma once
#include <cmath>
#include <vector>

#include "core/vec.h"
#include "sph/kernels/kernel.h"
#include "sph/neighbors/uniform_grid.h"

namespace lumiflow::sph {

template <int Dim>
struct BoundaryParticles {
  std::vector<Vec<Dim>> x;
  std::vector<double> psi;  // Ψ_b, kg/m^Dim · m^Dim = kg
  std::size_t size() const { return x.size(); }
};

// `layers` layers of wall particles outside every face of the box [lo, hi], on the lattice
// lo + (i + 1/2) s (s = the box size / round(size/spacing) per axis), so that the first wall
// layer sits one spacing from the first fluid layer.
template <int Dim>
BoundaryParticles<Dim> sample_box_walls(const Vec<Dim>& lo, const Vec<Dim>& hi, double spacing, int layers) {
  std::array<long, Dim> n{};
  Vec<Dim> s;
  long total = 1;
  for (int a = 0; a < Dim; ++a) {
    n[a] = std::max(1L, std::lround((hi[a] - lo[a]) / spacing));
    s[a] = (hi[a] - lo[a]) / static_cast<double>(n[a]);
    total *= n[a] + 2 * layers;
  }
  BoundaryParticles<Dim> b;
  for (long k = 0; k < total; ++k) {
    long rest = k;
    bool outside = false;
    Vec<Dim> x;
    for (int a = 0; a < Dim; ++a) {
      const long i = rest % (n[a] + 2 * layers) - layers;
      rest /= n[a] + 2 * layers;
      if (i < 0 || i >= n[a]) outside = true;
      x[a] = lo[a] + (static_cast<double>(i) + 0.5) * s[a];
    }
    if (outside) b.x.push_back(x);
  }
  return b;
}

// Akinci Eq. (4)–(5): Ψ_b = ρ0 / Σ_k W_bk over the wall particles.
template <int Dim>
void compute_boundary_psi(BoundaryParticles<Dim>& b, const Kernel<Dim>& w, double rho0, const UniformGrid<Dim>& grid) {
  b.psi.assign(b.size(), 0.0);
  const double h2 = w.h() * w.h();
  parallel_for(static_cast<std::ptrdiff_t>(b.size()), [&](std::ptrdiff_t i) {
    double sum = 0.0;
    const Vec<Dim> xi = b.x[static_cast<std::size_t>(i)];
    grid.for_each_candidate(xi, [&](std::uint32_t, const Vec<Dim>& xk) {
      const double r2 = length_squared(xi - xk);
      if (r2 < h2) sum += w.value(std::sqrt(r2));
    });
    b.psi[static_cast<std::size_t>(i)] = rho0 / sum;
  });
}

}  // namespace lumiflow::sph
