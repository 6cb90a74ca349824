// Fluid particles as a structure of arrays (one contiguous array per attribute, so that the
// density and force passes stream only what they read). All particles share one mass.
#pragma once
#include <cstddef>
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
  double mass = 0.0;              // kg (per m of depth in 2D)

  std::size_t size() const { return x.size(); }
  void resize(std::size_t n) {
    x.resize(n);
    v.resize(n);
    a.resize(n);
    rho.resize(n);
    p.resize(n);
    p_rho2.resize(n);
  }
};

}  // namespace lumiflow::sph
