// Registers the render family's solvers with the harness.
#pragma once
#include "harness/solver.h"

namespace lumiflow::render {
void register_solvers(harness::SolverRegistry& registry);
}  // namespace lumiflow::render
