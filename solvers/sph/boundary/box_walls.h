// The walls of the box container, as rules applied to one particle at the end of a step
// (Wcsph::integrate), after symplectic Euler has moved it:
//
//   clamp      seed §三(三)7: a particle past a wall is put back at the wall + eps, and its
//              normal velocity becomes −restitution × itself (seed: 0; §三(六): −0.7).
//   framework  docs/seed.md#fluid-reference-sph: within h of a wall the normal velocity is turned inward
//              and the whole velocity scaled by `attenuation`; the position is clamped to
//              [lo + h + eps, hi − h − eps].
//   particles  the wall particles (akinci2012.h) act through the density and pressure passes;
//              this rule is only their guard, the clamp with restitution 0: a free-surface
//              particle has p = 0 and feels no wall force, and without the guard it can enter
//              the wall layers, get compressed there and be thrown out.
//
// Each rule returns whether a clamp acted (counted by Wcsph::wall_clamps(); the framework
// rule counts nothing). The rules are forced inline: they run in the fused end-of-step loop.
#pragma once
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "core/vec.h"

namespace lumiflow::sph {

enum class WallModel { Clamp, Framework, Particles };

// The choices of the `walls` parameter: the names read, listed in errors, and their models.
inline const std::vector<std::pair<std::string, WallModel>> kWallModels = {
    {"clamp", WallModel::Clamp}, {"framework", WallModel::Framework}, {"particles", WallModel::Particles}};

// The box and the constants the wall rules need.
template <int Dim>
struct BoxWalls {
  Vec<Dim> lo, hi;
  double eps = 0.0;          // wall_eps: how far inside a wall a clamped particle is put
  double h = 0.0;            // support radius: the band of the framework walls
  double attenuation = 1.0;  // framework: velocity factor within the band
  double restitution = 0.0;  // clamp: normal velocity factor of a bounce
};

// Seed §三(三)7: the position clamped into the box, the normal velocity × −restitution when it
// points out of the box.
template <int Dim>
[[gnu::always_inline]] inline bool clamp_into_box(const BoxWalls<Dim>& w, double restitution, Vec<Dim>& x, Vec<Dim>& v) {
  bool clamped = false;
  for (int a = 0; a < Dim; ++a) {
    if (x[a] <= w.lo[a]) { x[a] = w.lo[a] + w.eps; if (v[a] < 0) v[a] = -restitution * v[a]; clamped = true; }
    if (x[a] >= w.hi[a]) { x[a] = w.hi[a] - w.eps; if (v[a] > 0) v[a] = -restitution * v[a]; clamped = true; }
  }
  return clamped;
}

// Framework-facts §2.3: inward normal velocity and attenuation within h of a wall, the position
// kept h + eps from every wall.
template <int Dim>
[[gnu::always_inline]] inline void framework_walls(const BoxWalls<Dim>& w, Vec<Dim>& x, Vec<Dim>& v) {
  bool near = false;
  for (int a = 0; a < Dim; ++a) {
    if (x[a] < w.lo[a] + w.h) { v[a] = std::abs(v[a]); near = true; }
    if (x[a] > w.hi[a] - w.h) { v[a] = -std::abs(v[a]); near = true; }
  }
  if (near) v *= w.attenuation;
  for (int a = 0; a < Dim; ++a) x[a] = std::clamp(x[a], w.lo[a] + w.h + w.eps, w.hi[a] - w.h - w.eps);
}

// The rules as types, so that the end-of-step loop is compiled once per model (no branch on
// the model per particle).
struct ClampWall {
  template <int Dim>
  [[gnu::always_inline]] static bool apply(const BoxWalls<Dim>& w, Vec<Dim>& x, Vec<Dim>& v) {
    return clamp_into_box(w, w.restitution, x, v);
  }
};
struct FrameworkWall {
  template <int Dim>
  [[gnu::always_inline]] static bool apply(const BoxWalls<Dim>& w, Vec<Dim>& x, Vec<Dim>& v) {
    framework_walls(w, x, v);
    return false;
  }
};
struct WallParticleGuard {
  template <int Dim>
  [[gnu::always_inline]] static bool apply(const BoxWalls<Dim>& w, Vec<Dim>& x, Vec<Dim>& v) {
    return clamp_into_box(w, 0.0, x, v);
  }
};

// Calls f.template operator()<Rule>() with the rule of `model`:
//   dispatch_wall_model(p.walls, [&]<class Wall>() { ... Wall::apply(walls, x, v) ... });
template <class F>
decltype(auto) dispatch_wall_model(WallModel model, F&& f) {
  switch (model) {
    case WallModel::Clamp: return std::forward<F>(f).template operator()<ClampWall>();
    case WallModel::Framework: return std::forward<F>(f).template operator()<FrameworkWall>();
    case WallModel::Particles: return std::forward<F>(f).template operator()<WallParticleGuard>();
  }
  return std::forward<F>(f).template operator()<ClampWall>();  // unreachable: the enum has three values
}

}  // namespace lumiflow::sph
