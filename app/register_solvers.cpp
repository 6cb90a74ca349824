#include "app/register_solvers.h"

#include "euler/register.h"
#include "render/register.h"
#include "sph/register.h"

namespace lumiflow {
harness::SolverRegistry make_registry() {
  harness::SolverRegistry registry;
  render::register_solvers(registry);
  euler::register_solvers(registry);
  sph::register_solvers(registry);
  return registry;
}
}  // namespace lumiflow
