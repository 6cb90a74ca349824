// Fluid particles as a structure of arrays (one contiguous array per attribute, so that the
// density and force passes stream only what they read). All particles share one mass.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/vec.h"

namespace lumiflow::sph {

template <int Dim>
struct ParticleSet {
  std::vector<Vec<Dim>> x;        // position, m
  std::vector<Vec<Dim>> v;        // velocity, m/s
  std::vector<Vec<Dim>> a;        // acceleration of the current step, m/s²
  std::vector<double> rho;        // density, kg/m^Dim
  std::vector<double> p;          // pressure, Pa
  std::vector<double> p_rho2;     // p/ρ², the factor of Eq. (20) (seed: pressDivDens2)
  std::vector<std::uint32_t> id;  // index at construction (particles are renumbered with reorder_every)
  double mass = 0.0;              // kg (per m of depth in 2D)

  std::size_t size() const { return x.size(); }
  void resize(std::size_t n) {
    x.resize(n);
    v.resize(n);
    a.resize(n);
    rho.resize(n);
    p.resize(n);
    p_rho2.resize(n);
    id.resize(n);
  }

  // Renumbers the particles: new particle k is old particle order[k].
  void permute(const std::vector<std::uint32_t>& order) {
    auto gather = [&](auto& a) {
      auto old = a;
      for (std::size_t k = 0; k < order.size(); ++k) a[k] = old[order[k]];
    };
    gather(x);
    gather(v);
    gather(a);
    gather(rho);
    gather(p);
    gather(p_rho2);
    gather(id);
  }
};

}  // namespace lumiflow::sph
