#include "sph/drivers/register.h"

#include "sph/drivers/sph_solvers.h"

namespace lumiflow::sph {
void register_solvers(harness::SolverRegistry& registry) {
  registry.add(wcsph_run_solver());
  registry.add(wcsph_stability_solver());
  registry.add(wcsph_threads_solver());
}
}  // namespace lumiflow::sph
