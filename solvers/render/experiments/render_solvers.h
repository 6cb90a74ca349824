// The render family's solver entries (one function per experiment driver).
#pragma once
#include "harness/solver.h"

namespace lumiflow::render {
harness::SolverInfo fresnel_curve_solver();
}  // namespace lumiflow::render
