// Validating a driver's parameters as the harness does (a reader rooted at /params), for the
// tests of hostile parameters.
#pragma once
#include <gtest/gtest.h>

#include <string>

#include "core/param_reader.h"
#include "harness/solver.h"

namespace lumiflow::testing {

// The memory estimate of a case whose parameters read without error.
inline MemoryEstimate validate_params(const harness::SolverInfo& solver, const Json& params) {
  ParamReader r(params, "/params");
  solver.validate(r);
  return r.memory_estimate();
}

// The ParamError of validating `params`; a test failure when there is none.
inline ParamError param_error_of(const harness::SolverInfo& solver, const Json& params) {
  try {
    validate_params(solver, params);
  } catch (const ParamError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for " << params.dump();
  return ParamError("", "");
}

// Validating `params` fails at `pointer` with a message containing `words`.
inline void expect_param_error(const harness::SolverInfo& solver, const Json& params, const std::string& pointer,
                               const std::string& words) {
  const ParamError e = param_error_of(solver, params);
  EXPECT_EQ(e.pointer(), pointer) << e.what();
  EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
}

}  // namespace lumiflow::testing
