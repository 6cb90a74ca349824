// Builds the registry of every solver family the program ships.
#pragma once
#include "harness/solver.h"

namespace lumiflow {
harness::SolverRegistry make_registry();
}
