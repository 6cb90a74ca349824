// Smoke scenes as data (experiments/scenes/euler/*.json):
//
//   {"dim": 2, "size": [100, 100], "cell_size": 0.5,
//    "sources": [{"cell": [33, 0], "velocity": [0, 1], "density": 1.0, "temperature": 1.0}],
//    "solids":  [{"lo": [25, 50], "hi": [74, 50]}]}
//
//   size       cells per axis (> 0); the last axis is "up" (y in 2D, z in 3D)
//   cell_size  Δx (> 0, length units; the framework's 0.5)
//   sources    cells whose density and temperature are set every step, and whose low faces on
//              every axis get the velocity (framework-facts §2.4 updateSources)
//   solids     boxes of solid cells, inclusive bounds
// seed_scene() builds the framework's layouts (§2.4 createSolids) for any size, for the
// benchmarks and the solver-scaling experiments.
#pragma once
#include <string>
#include <vector>

#include "core/param_reader.h"
#include "euler/grid/field.h"

namespace lumiflow::euler {

template <int Dim>
struct SmokeSource {
  IVec<Dim> cell{};
  RVec<Dim> velocity{};
  double density = 1.0;
  double temperature = 1.0;
};

template <int Dim>
struct SolidBox {
  IVec<Dim> lo{}, hi{};  // inclusive
};

template <int Dim>
struct Scene {
  IVec<Dim> size{};
  double cell_size = 0.5;
  std::vector<SmokeSource<Dim>> sources;
  std::vector<SolidBox<Dim>> solids;

  // Reads and checks a scene object (the "dim" key is read by the caller).
  void read(ParamReader& r) {
    r.require("size", size).get("cell_size", cell_size);
    for (int a = 0; a < Dim; ++a) r.check("size", size[a] > 0, "positive cell counts");
    r.check("cell_size", cell_size > 0, "a positive cell size");
    auto inside = [&](const IVec<Dim>& c) {
      for (int a = 0; a < Dim; ++a)
        if (c[a] < 0 || c[a] >= size[a]) return false;
      return true;
    };
    if (r.has("sources"))
      for (ParamReader& s : r.children("sources")) {
        SmokeSource<Dim> src;
        s.require("cell", src.cell).get("velocity", src.velocity).get("density", src.density).get("temperature", src.temperature);
        s.check("cell", inside(src.cell), "a cell inside the grid");
        s.finish();
        sources.push_back(src);
      }
    if (r.has("solids"))
      for (ParamReader& s : r.children("solids")) {
        SolidBox<Dim> b;
        s.require("lo", b.lo).require("hi", b.hi);
        s.check("lo", inside(b.lo), "a cell inside the grid");
        s.check("hi", inside(b.hi), "a cell inside the grid");
        for (int a = 0; a < Dim; ++a) s.check("hi", b.hi[a] >= b.lo[a], "hi >= lo on every axis");
        s.finish();
        solids.push_back(b);
      }
    for (const auto& src : sources)
      for (const auto& b : solids) {
        bool in = true;
        for (int a = 0; a < Dim; ++a) in = in && src.cell[a] >= b.lo[a] && src.cell[a] <= b.hi[a];
        r.check("sources", !in, "sources outside the solids");
      }
  }
};

// The framework's scene for any size (framework-facts §2.1, §2.4): 2D source at (nx/3, 0)
// with velocity (0, 1) and the plate row ny/2, i ∈ [nx/4, 3nx/4); 3D source at (nx/2, ny/2, 0)
// with velocity (0, 0, 1) and the 5×5×5 cube around the centre.
template <int Dim>
Scene<Dim> seed_scene(const IVec<Dim>& n, double cell_size = 0.5, bool solids = true) {
  Scene<Dim> s;
  s.size = n;
  s.cell_size = cell_size;
  SmokeSource<Dim> src;
  if constexpr (Dim == 2) {
    src.cell = {n[0] / 3, 0};
    src.velocity = {0.0, 1.0};
    if (solids) s.solids.push_back({{n[0] / 4, n[1] / 2}, {3 * n[0] / 4 - 1, n[1] / 2}});
  } else {
    src.cell = {n[0] / 2, n[1] / 2, 0};
    src.velocity = {0.0, 0.0, 1.0};
    if (solids) s.solids.push_back({{n[0] / 2 - 2, n[1] / 2 - 2, n[2] / 2 - 2}, {n[0] / 2 + 2, n[1] / 2 + 2, n[2] / 2 + 2}});
  }
  s.sources.push_back(src);
  return s;
}

}  // namespace lumiflow::euler
