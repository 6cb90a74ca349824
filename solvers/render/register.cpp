#include "render/register.h"

#include "render/experiments/render_solvers.h"

namespace lumiflow::render {
void register_solvers(harness::SolverRegistry& registry) { registry.add(fresnel_curve_solver()); }
}  // namespace lumiflow::render
