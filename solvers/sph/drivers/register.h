// Registers the sph family's solvers with the harness.
#pragma once
#include "harness/solver.h"

namespace lumiflow::sph {
void register_solvers(harness::SolverRegistry& registry);
}  // namespace lumiflow::sph
