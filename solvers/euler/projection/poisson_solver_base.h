// The members every Poisson solver shares: its name (the key that selected it), the stopping
// rule (tolerance, iteration limit with the solver's own default) and an empty setup for the
// solvers that prepare nothing. Each solver header (jacobi_undamped.h, ..., mgpcg.h) derives from it.
#pragma once
#include <string>
#include <vector>

#include "euler/projection/poisson_solver.h"

namespace lumiflow::euler::detail {

using Vector = std::vector<double>;  // a padded grid vector (PoissonLevel::vector())

template <int Dim>
class PoissonSolverBase : public PoissonSolver<Dim> {
 public:
  std::string name() const override { return name_; }
  void setup(const PoissonLevel<Dim>&) override {}

 protected:
  // `default_max_iterations` applies when the parameters leave max_iterations at 0.
  PoissonSolverBase(const PoissonParams& p, int default_max_iterations)
      : name_(p.solver), tolerance_(p.tolerance),
        max_iterations_(p.max_iterations > 0 ? p.max_iterations : default_max_iterations) {}

  std::string name_;
  double tolerance_;
  int max_iterations_;
};

}  // namespace lumiflow::euler::detail
