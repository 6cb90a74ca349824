// Registers the euler family's solvers with the harness.
#pragma once
#include "harness/solver.h"

namespace lumiflow::euler {
void register_solvers(harness::SolverRegistry& registry);
}  // namespace lumiflow::euler
