// The per-particle sums the incompressible solvers (DFSPH, IISPH) are built of, over the
// neighbour rows of the shared FluidState, with the gradient of the density kernel: their
// density change must be the time derivative of the density sum (seed Eq. (17)), or the solve
// would drive a density other than the one measured. Wall particles (Akinci et al. 2012) are
// static: they enter with Ψ_b in place of m, and with the fluid particle's own pressure term
// (Akinci Eq. (10)).
//
//   density_rate(i, u)           Dρ_i/Dt = Σ_j m (u_i − u_j)·∇W_ij + Σ_b Ψ_b u_i·∇W_ib
//                                (the density change of both papers)
//   pressure_acceleration(i, k)  −Σ_j m (k_i + k_j) ∇W_ij − Σ_b Ψ_b k_i ∇W_ib, with k = p/ρ²
//                                (IISPH) or κ/ρ (DFSPH)
//   stiffness_denominator(i)     |Σ_j m ∇W_ij + Σ_b Ψ_b ∇W_ib|² + Σ_j |m ∇W_ij|²: how much
//                                ρ_i responds to its own pressure term (DFSPH's factor is
//                                α_i = ρ_i / this; Ihmsen's a_ii is −dt²/ρ_i² × this)
//
// Each function gathers over particle i's rows only: the passes write per-particle values and
// give the same bits for any thread count. They are forced inline: they run in the solvers'
// loops over the particles.
//
// The kernel gradients ∇W_ij of every row entry are formed once per neighbour search
// (PairGradients) and read by every iteration of a solve: the positions do not move between
// the search and the next position update, and the stored values are those the sums would form
// (the same bits).
#pragma once
#include <vector>

#include "sph/fluid/fluid_state.h"
#include "sph/particles/particle_loops.h"

namespace lumiflow::sph {

// ∇W(x_i − x_j) of the density kernel for every entry of the fluid and wall rows, row i at
// [offset[i], offset[i + 1]).
template <int Dim>
struct PairGradients {
  std::vector<std::size_t> offset, wall_offset;
  std::vector<Vec<Dim>> fluid, wall;

  void build(const FluidState<Dim>& s) {
    const std::size_t n = s.fluid.size();
    const bool walls = s.boundary.size() > 0;
    offset.assign(n + 1, 0);
    wall_offset.assign(n + 1, 0);
    for (std::size_t i = 0; i < n; ++i) {
      offset[i + 1] = offset[i] + s.nbr.row(i).size();
      if (walls) wall_offset[i + 1] = wall_offset[i] + s.boundary_nbr.row(i).size();
    }
    fluid.resize(offset[n]);
    wall.resize(wall_offset[n]);
    const Kernel<Dim> w = s.w_density;
    const Vec<Dim>* x = s.fluid.x.data();
    const Vec<Dim>* xb = s.boundary.x.data();
    for_each_chunk(n, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) {
        const Vec<Dim> xi = x[i];
        Vec<Dim>* g = fluid.data() + offset[i];
        for (std::uint32_t j : s.nbr.row(i)) {
          const Vec<Dim> rij = xi - x[j];
          *g++ = w.gradient(rij, length(rij));
        }
        if (walls) {
          Vec<Dim>* gb = wall.data() + wall_offset[i];
          for (std::uint32_t k : s.boundary_nbr.row(i)) {
            const Vec<Dim> rib = xi - xb[k];
            *gb++ = w.gradient(rib, length(rib));
          }
        }
      }
    });
  }
};

template <int Dim>
struct PressureTerms {
  using V = Vec<Dim>;
  PressureTerms(const FluidState<Dim>& s, const PairGradients<Dim>& g)
      : m(s.fluid.mass), psi(s.boundary.psi.data()), nbr(&s.nbr), boundary_nbr(&s.boundary_nbr),
        grad(g.fluid.data()), wall_grad(g.wall.data()), offset(g.offset.data()), wall_offset(g.wall_offset.data()),
        walls(s.boundary.size() > 0) {}

  double m;
  const double* psi;
  const NeighborList* nbr;
  const NeighborList* boundary_nbr;
  const V* grad;
  const V* wall_grad;
  const std::size_t* offset;
  const std::size_t* wall_offset;
  bool walls;

  [[gnu::always_inline]] double density_rate(std::size_t i, const V* u) const {
    const V ui = u[i];
    const V* g = grad + offset[i];
    double fluid = 0.0;
    for (std::uint32_t j : nbr->row(i)) fluid += dot(ui - u[j], *g++);
    double rate = m * fluid;
    if (walls) {
      const V* gb = wall_grad + wall_offset[i];
      for (std::uint32_t b : boundary_nbr->row(i)) rate += psi[b] * dot(ui, *gb++);
    }
    return rate;
  }

  [[gnu::always_inline]] V pressure_acceleration(std::size_t i, const double* k) const {
    const double ki = k[i];
    const V* g = grad + offset[i];
    V a{};
    for (std::uint32_t j : nbr->row(i)) a -= *g++ * (ki + k[j]);
    a *= m;
    if (walls) {
      const V* gb = wall_grad + wall_offset[i];
      V ab{};
      for (std::uint32_t b : boundary_nbr->row(i)) ab -= *gb++ * psi[b];
      a += ab * ki;
    }
    return a;
  }

  [[gnu::always_inline]] double stiffness_denominator(std::size_t i) const {
    const V* gp = grad + offset[i];
    V g{};
    double sq = 0.0;
    for (std::size_t t = 0, e = nbr->row(i).size(); t < e; ++t) {
      const V gj = gp[t] * m;
      g += gj;
      sq += length_squared(gj);
    }
    if (walls) {
      const V* gb = wall_grad + wall_offset[i];
      for (std::uint32_t b : boundary_nbr->row(i)) g += *gb++ * psi[b];
    }
    return length_squared(g) + sq;
  }
};

}  // namespace lumiflow::sph
