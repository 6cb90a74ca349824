// The sph family's solver entries (one function per experiment driver).
#pragma once
#include "harness/solver.h"

namespace lumiflow::sph {
harness::SolverInfo wcsph_run_solver();
harness::SolverInfo wcsph_stability_solver();
harness::SolverInfo wcsph_threads_solver();
}  // namespace lumiflow::sph
