// The sph family's solver entries (one function per experiment driver) and their table, the
// one list register_solvers registers.
#pragma once
#include <array>

#include "harness/solver.h"

namespace lumiflow::sph {
harness::SolverInfo wcsph_run_solver();
harness::SolverInfo wcsph_stability_solver();
harness::SolverInfo wcsph_threads_solver();
harness::SolverInfo sph_run_solver();

struct SphSolverEntry {
  const char* name;  // the solver name experiments use (the same as make()'s)
  harness::SolverInfo (*make)();
};
inline constexpr std::array<SphSolverEntry, 4> kSphSolvers = {{
    {"wcsph_run", &wcsph_run_solver},              // WCSPH (Becker & Teschner 2007): one scene's evolution
    {"wcsph_stability", &wcsph_stability_solver},  // WCSPH: largest stable time step
    {"wcsph_threads", &wcsph_threads_solver},      // WCSPH: phase times, 1 vs N threads
    {"sph_run", &sph_run_solver},                  // WCSPH, DFSPH or IISPH (key `solver`): one scene's evolution
}};
}  // namespace lumiflow::sph
