// Fluid blocks to particles: floor(size/spacing) particles per axis (the framework's
// addFluidBlock), at cell centres, with an optional deterministic jitter drawn from one
// counter-seeded stream per particle (the framework used a fresh random_device per call).
#pragma once
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/rng.h"
#include "core/vec.h"

namespace lumiflow::sph {

template <int Dim>
void sample_block(const Vec<Dim>& lo, const Vec<Dim>& hi, double spacing, double jitter, std::uint64_t seed,
                  std::vector<Vec<Dim>>& out) {
  std::array<long, Dim> n{};
  long total = 1;
  for (int a = 0; a < Dim; ++a) {
    // The small slack keeps 1.6/0.02 at 80 despite rounding.
    n[a] = static_cast<long>(std::floor((hi[a] - lo[a]) / spacing + 1e-6));
    total *= n[a];
  }
  out.reserve(out.size() + static_cast<std::size_t>(total));
  for (long k = 0; k < total; ++k) {
    long rest = k;
    Vec<Dim> x;
    Rng rng(seed, {static_cast<std::uint64_t>(out.size())});
    for (int a = 0; a < Dim; ++a) {
      const long i = rest % n[a];
      rest /= n[a];
      const double u = jitter > 0 ? jitter * (rng.uniform() - 0.5) : 0.0;
      x[a] = lo[a] + (static_cast<double>(i) + 0.5 + u) * spacing;
    }
    out.push_back(x);
  }
}

}  // namespace lumiflow::sph
