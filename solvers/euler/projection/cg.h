// Unpreconditioned conjugate gradients (M = I): the reference point for the preconditioners.
#pragma once
#include "euler/projection/pcg.h"
#include "euler/projection/poisson_solver_base.h"

namespace lumiflow::euler::detail {

template <int Dim>
class PlainCg final : public PoissonSolverBase<Dim> {
 public:
  explicit PlainCg(const PoissonParams& p) : PoissonSolverBase<Dim>(p, 2000) {}
  PoissonStats solve(const PoissonLevel<Dim>& A, const Vector& b, Vector& x, const PoissonMonitor& monitor) override {
    auto identity = [](const std::vector<double>& r, std::vector<double>& z) { z = r; };
    return pcg(A, b, x, this->tolerance_, this->max_iterations_, work_, identity, monitor);
  }

 private:
  PcgWork work_;
};

}  // namespace lumiflow::euler::detail
