#include "render/drivers/register.h"

#include "render/drivers/render_solvers.h"

namespace lumiflow::render {
void register_solvers(harness::SolverRegistry& registry) {
  registry.add(fresnel_curve_solver());
  registry.add(render_image_solver());
  registry.add(dielectric_compare_solver());
  registry.add(roulette_study_solver());
  registry.add(integrator_compare_solver());
  registry.add(render_vs_reference_solver());
}
}  // namespace lumiflow::render
