#include "euler/register.h"

namespace lumiflow::euler {
void register_solvers(harness::SolverRegistry& /*registry*/) {}
}  // namespace lumiflow::euler
