// The choice of the pressure solver (key `solver` of the sph_run driver): one {name, factory}
// table. Every solver runs the same scene (WcsphParams) through the SphSolver interface.
//   wcsph  weakly compressible SPH, Tait equation of state (wcsph/wcsph.h)
//   dfsph  divergence-free SPH (dfsph/dfsph.h)
//   iisph  implicit incompressible SPH (iisph/iisph.h)
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "sph/dfsph/dfsph.h"
#include "sph/iisph/iisph.h"
#include "sph/wcsph/wcsph.h"

namespace lumiflow::sph {

enum class PressureSolver { Wcsph, Dfsph, Iisph };

template <int Dim>
struct PressureSolverEntry {
  const char* name;
  PressureSolver kind;
  std::unique_ptr<SphSolver<Dim>> (*make)(const WcsphParams&, const PressureSolveParams&, std::uint64_t seed);
};

template <int Dim>
inline constexpr std::array<PressureSolverEntry<Dim>, 3> kPressureSolverTable = {{
    {"wcsph", PressureSolver::Wcsph,
     [](const WcsphParams& p, const PressureSolveParams&, std::uint64_t seed) -> std::unique_ptr<SphSolver<Dim>> {
       return std::make_unique<Wcsph<Dim>>(p, seed);
     }},
    {"dfsph", PressureSolver::Dfsph,
     [](const WcsphParams& p, const PressureSolveParams& q, std::uint64_t seed) -> std::unique_ptr<SphSolver<Dim>> {
       return std::make_unique<Dfsph<Dim>>(p, q, seed);
     }},
    {"iisph", PressureSolver::Iisph,
     [](const WcsphParams& p, const PressureSolveParams& q, std::uint64_t seed) -> std::unique_ptr<SphSolver<Dim>> {
       return std::make_unique<Iisph<Dim>>(p, q, seed);
     }},
}};

// The names, for ParamReader::get_enum (which lists them in its error).
inline std::vector<std::pair<std::string, PressureSolver>> pressure_solver_names() {
  std::vector<std::pair<std::string, PressureSolver>> out;
  for (const auto& e : kPressureSolverTable<2>) out.emplace_back(e.name, e.kind);
  return out;
}

template <int Dim>
std::unique_ptr<SphSolver<Dim>> make_pressure_solver(PressureSolver kind, const WcsphParams& p,
                                                     const PressureSolveParams& q, std::uint64_t seed) {
  for (const auto& e : kPressureSolverTable<Dim>)
    if (e.kind == kind) return e.make(p, q, seed);
  return nullptr;  // unreachable: the table lists every value
}

}  // namespace lumiflow::sph
