// Russian roulette (Arvo & Kirk 1990; pbrt-v4 §13.1.4), three variants and none:
//   none        never stop early (paths end at the depth cap)
//   seed        the seed report's: at every call stop with probability stop_p (1e-4), no
//               compensation — biased (energy is lost with probability stop_p per call)
//   fixed       from depth min_depth on, stop with probability q and divide survivors by 1 − q
//   throughput  from depth min_depth on, q = max(0, 1 − max component of the path
//               throughput β) and divide by 1 − q (pbrt-v4's rule)
// The two compensated variants are unbiased: E[X / (1 − q) · 1{survive}] = E[X].
#pragma once
#include <algorithm>

#include "core/param_reader.h"
#include "core/rng.h"
#include "core/vec.h"

namespace lumiflow::render {

enum class RouletteKind { None, Seed, Fixed, Throughput };

struct RouletteParams {
  RouletteKind kind = RouletteKind::None;
  double stop_p = 1e-4;  // seed: stop probability per call
  double q = 0.25;       // fixed: stop probability per bounce
  int min_depth = 3;     // fixed/throughput: first depth at which roulette may stop a path

  void read(ParamReader& r, const std::string& prefix) {
    r.get_enum(prefix + "roulette", kind,
               {{"none", RouletteKind::None}, {"seed", RouletteKind::Seed}, {"fixed", RouletteKind::Fixed},
                {"throughput", RouletteKind::Throughput}});
    r.get(prefix + "roulette_stop_p", stop_p).get(prefix + "roulette_q", q).get(prefix + "roulette_min_depth", min_depth);
    r.check(prefix + "roulette_stop_p", stop_p >= 0 && stop_p < 1, "a probability in [0, 1)");
    r.check(prefix + "roulette_q", q >= 0 && q < 1, "a probability in [0, 1)");
    r.check(prefix + "roulette_min_depth", min_depth >= 0, "a depth >= 0");
  }
};

// The roulette weight at `depth` for a path of throughput `beta`: 0 when the path stops,
// otherwise the factor its estimate is multiplied by (1/(1 − q); 1 for the seed variant).
// Draws a random number only when roulette is active at this depth.
inline double roulette_weight(const RouletteParams& p, int depth, const Vec3& beta, Rng& rng) {
  switch (p.kind) {
    case RouletteKind::None: return 1.0;
    case RouletteKind::Seed: return rng.uniform() < p.stop_p ? 0.0 : 1.0;
    case RouletteKind::Fixed:
      if (depth < p.min_depth) return 1.0;
      return rng.uniform() < p.q ? 0.0 : 1.0 / (1.0 - p.q);
    case RouletteKind::Throughput: {
      if (depth < p.min_depth) return 1.0;
      const double q = std::max(0.0, 1.0 - max_component(beta));
      if (q <= 0.0) return 1.0;
      return rng.uniform() < q ? 0.0 : 1.0 / (1.0 - q);
    }
  }
  return 1.0;
}

}  // namespace lumiflow::render
