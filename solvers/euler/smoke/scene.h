// Smoke scenes as data (experiments/scenes/euler/*.json):
//
//   {"dim": 2, "size": [100, 100], "cell_size": 0.5,
//    "sources": [{"cell": [33, 0], "velocity": [0, 1], "density": 1.0, "temperature": 1.0}],
//    "solids":  [{"lo": [25, 50], "hi": [74, 50]}]}
//
//   size       cells per axis (1 to kMaxCellsPerAxis, at most kMaxCells in all); the last axis
//              is "up" (y in 2D, z in 3D)
//   cell_size  Δx (1e-6 to 1e6 length units; the framework's 0.5)
//   sources    cells whose density (0 to 1e6) and temperature (|T| ≤ 1e6) are set every step,
//              and whose low faces on every axis get the velocity (|u| ≤ 1e6 per component;
//              docs/seed.md#fluid-sources-solids)
//   solids     boxes of solid cells, inclusive bounds
// At most kMaxSceneBoxes sources and as many solids. The limits keep every derived quantity
// finite (h^Dim, u² h^Dim, the Boussinesq force) and the cell indices within int.
// seed_scene() builds the framework's layouts (§2.4 createSolids) for any size, for the
// benchmarks and the solver-scaling experiments.
#pragma once
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "core/param_reader.h"
#include "euler/grid/field.h"

namespace lumiflow::euler {

inline constexpr int kMaxCellsPerAxis = 65536;
inline constexpr double kMaxCells = 2147483647.0;  // 2^31 − 1: int cell coordinates and labels
inline constexpr std::size_t kMaxSceneBoxes = 4096;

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
    double cells = 1;
    for (int a = 0; a < Dim; ++a) {
      r.check("size", size[a] > 0, "positive cell counts");
      r.check("size", size[a] <= kMaxCellsPerAxis, "at most " + std::to_string(kMaxCellsPerAxis) + " cells per axis");
      cells *= size[a];
    }
    r.check("size", cells <= kMaxCells, "at most 2147483647 cells in all");
    r.check("cell_size", cell_size > 0, "a positive cell size");
    r.check("cell_size", cell_size >= 1e-6 && cell_size <= 1e6, "a cell size of 1e-6 to 1e6");

    auto inside = [&](const IVec<Dim>& c) {
      for (int a = 0; a < Dim; ++a)
        if (c[a] < 0 || c[a] >= size[a]) return false;
      return true;
    };
    std::vector<ParamReader> source_readers = r.children("sources");  // kept: the solid check names the source
    for (ParamReader& s : source_readers) {
      SmokeSource<Dim> src;
      s.require("cell", src.cell).get("velocity", src.velocity).get("density", src.density).get("temperature", src.temperature);
      s.check("cell", inside(src.cell), "a cell inside the grid");
      s.check("density", src.density >= 0 && src.density <= 1e6, "a smoke density of 0 to 1e6");
      s.check("temperature", std::abs(src.temperature) <= 1e6, "a temperature of at most 1e6 in magnitude");
      for (int a = 0; a < Dim; ++a)
        s.check("velocity", std::abs(src.velocity[a]) <= 1e6, "velocity components of at most 1e6 in magnitude");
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
    r.check("sources", sources.size() <= kMaxSceneBoxes, "at most " + std::to_string(kMaxSceneBoxes) + " sources");
    r.check("solids", solids.size() <= kMaxSceneBoxes, "at most " + std::to_string(kMaxSceneBoxes) + " solid boxes");
    for (std::size_t i = 0; i < sources.size(); ++i)
      for (std::size_t k = 0; k < solids.size(); ++k) {
        bool in = true;
        for (int a = 0; a < Dim; ++a) in = in && sources[i].cell[a] >= solids[k].lo[a] && sources[i].cell[a] <= solids[k].hi[a];
        source_readers[i].check("cell", !in, "a source cell outside the solids (it is in solid box " + std::to_string(k) + ")");
      }
  }
};

// The framework's scene for any size (docs/seed.md#fluid-defaults, #fluid-sources-solids): 2D source at (nx/3, 0)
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
