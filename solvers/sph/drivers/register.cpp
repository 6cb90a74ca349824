#include "sph/drivers/register.h"

#include "sph/drivers/sph_solvers.h"

namespace lumiflow::sph {
void register_solvers(harness::SolverRegistry& registry) {
  for (const SphSolverEntry& entry : kSphSolvers) registry.add(entry.make());
}
}  // namespace lumiflow::sph
