// The euler family's solver drivers (registered in euler/register.cpp).
#pragma once
#include "harness/solver.h"

namespace lumiflow::euler {
harness::SolverInfo smoke_solver_info();
harness::SolverInfo poisson_scaling_solver_info();
}  // namespace lumiflow::euler
