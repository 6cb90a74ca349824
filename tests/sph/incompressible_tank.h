// The hydrostatic tank of the incompressible solvers' oracles (incompressible_test.cpp in 2D,
// incompressible_tank3d_test.cpp in 3D): a closed box with wall particles, a column at rest,
// settled under a drag, then free; what the tests assert about it is in incompressible_test.cpp.
#pragma once
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "sph/dfsph/dfsph.h"
#include "sph/iisph/iisph.h"
#include "tank_scene.h"

namespace lumiflow::sph {

enum class Method { Dfsph, Iisph };

template <int Dim>
inline std::unique_ptr<SphSolver<Dim>> make(Method m, const WcsphParams& p, const PressureSolveParams& q, std::uint64_t seed = 0) {
  if (m == Method::Dfsph) return std::make_unique<Dfsph<Dim>>(p, q, seed);
  return std::make_unique<Iisph<Dim>>(p, q, seed);
}

// A closed box of width w and height 2 × height (Dim−1 horizontal axes of width w), a column
// of `height` at rest, wall particles, lattice mass rule, Müller viscosity.
template <int Dim>
WcsphParams tank(double width, double height, double spacing, double h_ratio, KernelKind kernel) {
  WcsphParams p = closed_tank<Dim>(width, height, spacing, h_ratio);
  p.density_kernel = kernel;
  p.pressure_kernel = kernel;
  p.viscosity = 1.0;
  p.time_step = TimeStepRule::Cfl;
  p.dt = 2e-3;
  return p;
}

struct TankResult {
  double rms_speed, compression, max_layer_error;
  int layers;
  double profile_ratio;  // least-squares factor of the layer pressures on the reference profile
  // The worst layer of the SPH interpolant of the pressure at the particles (Shepard form,
  // Σ_j V_j p_j W_ij / Σ_j V_j W_ij with V_j = m / ρ_j, the particle itself included).
  double max_interpolated_layer_error;
};

template <int Dim>
TankResult settle(Method method, const WcsphParams& p, const PressureSolveParams& q, double t_end) {
  WcsphParams settling = p;
  settling.damping = 10.0;  // 1/s, off for the last third of the run
  auto s = make<Dim>(method, settling, q);
  while (s->time() < 2.0 * t_end / 3.0) s->step();
  s->set_damping(0.0);
  while (s->time() < t_end - 0.1) s->step();
  // The pressure averaged over the last 0.1 s: the solves stop at a mean tolerance, so a
  // single step's pressure carries the noise of the modes the h = 2 spacings operator cannot
  // see (odd–even decoupling on the lattice).
  std::vector<double> p_mean(s->fluid().size(), 0.0);
  int samples = 0;
  while (s->time() < t_end) {
    s->step();
    for (std::size_t i = 0; i < p_mean.size(); ++i) p_mean[i] += s->fluid().p[i];
    ++samples;
  }
  for (double& v : p_mean) v /= samples;
  // The densities of the final positions (DFSPH's step ends with them; IISPH's begins with them).
  s->update_density();
  const auto& f = s->fluid();
  double top = -1e300;
  for (const auto& x : f.x) top = std::max(top, x[1]);
  // ρ0 g (H − y) as the weight of the fluid above y per unit area (whatever packing the
  // column settled into): the particles above, plus half of those in the same layer.
  double area = 1.0;
  for (int a = 0; a < Dim; ++a)
    if (a != 1) area *= p.box_hi[static_cast<std::size_t>(a)] - p.box_lo[static_cast<std::size_t>(a)];
  std::vector<double> ref(f.size(), 0.0);
  for (std::size_t i = 0; i < f.size(); ++i) {
    double above = 0;
    for (std::size_t j = 0; j < f.size(); ++j) {
      const double dy = f.x[j][1] - f.x[i][1];
      above += dy > 0.5 * p.spacing ? 1.0 : (dy >= -0.5 * p.spacing ? 0.5 : 0.0);
    }
    ref[i] = 9.81 * f.mass * above / area;
  }
  // The SPH interpolant (Shepard form) of the pressure and, with the same weights, of the
  // reference: near the floor a neighbourhood is one-sided, and the interpolant of a linear
  // profile is its value at the neighbourhood's centre, not at the particle.
  const FluidState<Dim>& st = s->state();
  std::vector<double> p_interp(f.size(), 0.0), ref_interp(f.size(), 0.0);
  const double w0 = st.w_density.value(0.0);
  for (std::size_t i = 0; i < f.size(); ++i) {
    const double vi = f.mass / f.rho[i] * w0;
    double sp = vi * p_mean[i], sr = vi * ref[i], sw = vi;
    for (std::uint32_t j : st.nbr.row(i)) {
      const double vw = f.mass / f.rho[j] * st.w_density.value(length(f.x[i] - f.x[j]));
      sp += vw * p_mean[j];
      sr += vw * ref[j];
      sw += vw;
    }
    p_interp[i] = sp / sw;
    ref_interp[i] = sr / sw;
  }
  std::vector<double> lp(400, 0.0), lpi(400, 0.0), lref(400, 0.0), lrefi(400, 0.0), ly(400, 0.0);
  std::vector<int> ln(400, 0);
  for (std::size_t i = 0; i < f.size(); ++i) {
    // Away from the side walls too: a particle next to one has half a neighbourhood there.
    bool near_wall = false;
    for (int a = 0; a < Dim; ++a)
      if (a != 1)
        near_wall |= f.x[i][a] < p.box_lo[static_cast<std::size_t>(a)] + p.h ||
                     f.x[i][a] > p.box_hi[static_cast<std::size_t>(a)] - p.h;
    if (near_wall) continue;
    const auto L = static_cast<std::size_t>(std::floor(f.x[i][1] / p.spacing));
    lp[L] += p_mean[i];
    lpi[L] += p_interp[i];
    lref[L] += ref[i];
    lrefi[L] += ref_interp[i];
    ly[L] += f.x[i][1];
    ++ln[L];
  }
  double worst = 0, worst_interpolated = 0, pr = 0, rr = 0;
  int layers = 0;
  for (std::size_t L = 0; L < lp.size(); ++L) {
    if (ln[L] == 0) continue;
    const double y = ly[L] / ln[L];
    // Below the free-surface layer (a kernel deficit) and above the wall particles' reach.
    if (y > top - 2 * p.h || y < p.h) continue;
    worst = std::max(worst, std::abs(lp[L] - lref[L]) / lref[L]);
    worst_interpolated = std::max(worst_interpolated, std::abs(lpi[L] - lrefi[L]) / lrefi[L]);
    pr += lp[L] * lref[L];
    rr += lref[L] * lref[L];
    ++layers;
  }
  const double vrms = std::sqrt(2 * s->kinetic_energy() / (f.mass * static_cast<double>(f.size())));
  return {vrms, s->mean_compression(), worst, layers, pr / rr, worst_interpolated};
}

inline void print(const char* name, const TankResult& r) {
  std::printf("%s: rms speed %.2e m/s, mean compression %.3e, pressure profile / reference %.4f, worst layer error %.4f"
              " (%d layers), interpolated %.4f\n", name, r.rms_speed, r.compression, r.profile_ratio, r.max_layer_error, r.layers,
              r.max_interpolated_layer_error);
}

// Cubic spline at h = 2 spacings (S = 1.012 in 2D, 1.020 in 3D on the lattice with the lattice
// mass rule; the column's packing moves off the lattice as it settles). 2D: 400 particles, 1 s;
// 3D: 1,000 particles, 1.5 s (IISPH 3 s). The measured values are in the comments.
inline void expect_at_rest(const TankResult& r, const PressureSolveParams& q, double speed, double profile, double layer) {
  EXPECT_LT(r.rms_speed, speed);
  EXPECT_LE(r.compression, q.density_tolerance);
  EXPECT_LT(std::abs(r.profile_ratio - 1.0), profile);
  EXPECT_LT(r.max_layer_error, layer);
  EXPECT_GE(r.layers, 3);
}

}  // namespace lumiflow::sph
