// Bad input to the incompressible solvers through the sph_run driver's reader: a ParamError
// naming the key and what was expected (tolerances ≤ 0, caps < 1, a CFL factor outside (0, 1],
// an unknown solver name, a relaxation or warm-start factor outside (0, 1], dt_min outside
// (0, dt]); the
// defaults validate, and the shipped sph_solvers cases' step counts are checked against dt_min.
#include <gtest/gtest.h>

#include "support/param_errors.h"

#include "sph/drivers/sph_solvers.h"

namespace lumiflow::sph {
namespace {

using lumiflow::testing::expect_param_error;
using lumiflow::testing::validate_params;

Json with(Json j) {
  j["t_end"] = 0.1;
  return j;
}

TEST(PressureSolveParams, DefaultsValidate) {
  const harness::SolverInfo s = sph_run_solver();
  for (const char* name : {"wcsph", "dfsph", "iisph"}) EXPECT_NO_THROW(validate_params(s, with({{"solver", name}})));
}

TEST(PressureSolveParams, BadValuesNameTheKey) {
  const harness::SolverInfo s = sph_run_solver();
  expect_param_error(s, with({{"solver", "pcisph"}}), "/params/solver", "expected one of \"wcsph\", \"dfsph\", \"iisph\"");
  expect_param_error(s, with({{"solver", "dfsph"}, {"density_tolerance", 0.0}}), "/params/density_tolerance",
                     "positive density tolerance");
  expect_param_error(s, with({{"solver", "dfsph"}, {"density_tolerance", -1e-4}}), "/params/density_tolerance",
                     "positive density tolerance");
  expect_param_error(s, with({{"solver", "dfsph"}, {"divergence_tolerance", 0.0}}), "/params/divergence_tolerance",
                     "positive divergence tolerance");
  expect_param_error(s, with({{"solver", "iisph"}, {"max_iterations", 0}}), "/params/max_iterations", "iteration cap of 1");
  expect_param_error(s, with({{"solver", "dfsph"}, {"max_divergence_iterations", 0}}), "/params/max_divergence_iterations",
                     "iteration cap of 1");
  expect_param_error(s, with({{"solver", "dfsph"}, {"cfl", 0.0}}), "/params/cfl", "CFL number in (0, 1]");
  expect_param_error(s, with({{"solver", "dfsph"}, {"cfl", 1.5}}), "/params/cfl", "CFL number in (0, 1]");
  expect_param_error(s, with({{"solver", "iisph"}, {"omega", 0.0}}), "/params/omega", "relaxation factor in (0, 1]");
  expect_param_error(s, with({{"solver", "iisph"}, {"omega", 1.2}}), "/params/omega", "relaxation factor in (0, 1]");
  expect_param_error(s, with({{"solver", "dfsph"}, {"density_relaxation", 0.0}}), "/params/density_relaxation",
                     "relaxation factor in (0, 2)");
  expect_param_error(s, with({{"solver", "dfsph"}, {"density_relaxation", 2.0}}), "/params/density_relaxation",
                     "relaxation factor in (0, 2)");
  expect_param_error(s, with({{"solver", "dfsph"}, {"warm_start_factor", 0.0}}), "/params/warm_start_factor",
                     "warm-start fraction in (0, 1]");
  expect_param_error(s, with({{"solver", "dfsph"}, {"warm_start_factor", 1.5}}), "/params/warm_start_factor",
                     "warm-start fraction in (0, 1]");
  expect_param_error(s, with({{"solver", "dfsph"}, {"dt_min", 0.0}}), "/params/dt_min", "positive shortest time step");
  expect_param_error(s, with({{"solver", "dfsph"}, {"dt", 1e-3}, {"dt_min", 2e-3}}), "/params/dt_min", "at most dt");
  expect_param_error(s, with({{"solver", "dfsph"}, {"warm_start", 1}}), "/params/warm_start", "");
  // The CFL rule's shortest step bounds the step count.
  expect_param_error(s, {{"solver", "dfsph"}, {"time_step", "cfl"}, {"t_end", 1e4}, {"dt_min", 1e-5}}, "/params/dt_min",
                     "time step of at least t_end");
  // wcsph_run takes none of these keys.
  expect_param_error(wcsph_run_solver(), with({{"solver", "dfsph"}}), "/params/solver", "");
}

}  // namespace
}  // namespace lumiflow::sph
