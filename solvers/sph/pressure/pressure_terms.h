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
// (the same bits). The pass that forms them also sums the density and the stiffness
// denominator (PairGradients::build), so that each pair's distance and kernel
// are evaluated once a step, not in three passes over the rows.
#pragma once
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/blowup.h"
#include "sph/fluid/fluid_state.h"
#include "sph/particles/particle_loops.h"

namespace lumiflow::sph {

// ∇W(x_i − x_j) of the density kernel for every entry of the fluid and wall rows, row i at
// [offset[i], offset[i + 1]).
template <int Dim>
struct PairGradients {
  std::vector<std::size_t> offset, wall_offset;
  std::vector<Vec<Dim>> fluid, wall;

  // The gradients of the rows of the last neighbour search, and in the same pass the density
  // ρ_i = Σ_j m W_ij + Σ_b Ψ_b W_ib (seed Eq. (17), Akinci 2012 Eq. (5)) into s.fluid.rho and
  // the stiffness denominator of each particle into `denominator`: the sums of
  // FluidState::compute_density and of PressureTerms::stiffness_denominator term for term and
  // in their order, so the same bits. For a box without periodic axes (the incompressible
  // solvers refuse them). A non-finite density is a BlowUpError(step, "density").
  void build(FluidState<Dim>& s, std::int64_t step, std::vector<double>& denominator) {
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
    denominator.resize(n);
    const Kernel<Dim> w = s.w_density;
    const double m = s.fluid.mass, w0 = w.value(0.0);
    const Vec<Dim>* x = s.fluid.x.data();
    const Vec<Dim>* xb = s.boundary.x.data();
    const double* psi = s.boundary.psi.data();
    double* rho_out = s.fluid.rho.data();
    double* den = denominator.data();
    std::vector<std::uint8_t> bad(chunk_count(n), 0);
    for_each_chunk(n, [&](std::size_t b, std::size_t e) {
      bool chunk_bad = false;
      for (std::size_t i = b; i < e; ++i) {
        const Vec<Dim> xi = x[i];
        Vec<Dim>* g = fluid.data() + offset[i];
        double sum = w0, sq = 0.0;
        Vec<Dim> gsum{};
        for (std::uint32_t j : s.nbr.row(i)) {
          const Vec<Dim> rij = xi - x[j];
          const double r = length(rij);
          sum += w.value(r);
          const Vec<Dim> gij = w.gradient(rij, r);
          *g++ = gij;
          const Vec<Dim> gj = gij * m;
          gsum += gj;
          sq += length_squared(gj);
        }
        double rho = m * sum;
        if (walls) {
          Vec<Dim>* gb = wall.data() + wall_offset[i];
          for (std::uint32_t k : s.boundary_nbr.row(i)) {
            const Vec<Dim> rib = xi - xb[k];
            const double r = length(rib);
            rho += psi[k] * w.value(r);
            const Vec<Dim> gik = w.gradient(rib, r);
            *gb++ = gik;
            gsum += gik * psi[k];
          }
        }
        rho_out[i] = rho;
        den[i] = length_squared(gsum) + sq;
        chunk_bad |= !std::isfinite(rho);
      }
      bad[b / chunk_size(n)] = chunk_bad;
    });
    if (any_set(bad)) throw BlowUpError(step, "density", "non-finite density");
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
