#include "app/register_solvers.h"

#include "euler/drivers/register.h"
#include "render/drivers/register.h"
#include "sph/drivers/register.h"

namespace lumiflow {
harness::SolverRegistry make_registry() {
  harness::SolverRegistry registry;
  render::register_solvers(registry);
  euler::register_solvers(registry);
  sph::register_solvers(registry);
  return registry;
}
}  // namespace lumiflow
