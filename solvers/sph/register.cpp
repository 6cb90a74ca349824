#include "sph/register.h"

namespace lumiflow::sph {
void register_solvers(harness::SolverRegistry& /*registry*/) {}
}  // namespace lumiflow::sph
