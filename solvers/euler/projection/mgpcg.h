// Multigrid-preconditioned CG: one symmetric V-cycle (multigrid.h) per CG iteration. The
// iteration count to a fixed relative residual stays flat as the grid grows.
#pragma once
#include "euler/projection/multigrid.h"
#include "euler/projection/pcg.h"
#include "euler/projection/poisson_solver_base.h"

namespace lumiflow::euler::detail {

template <int Dim>
class MgPcg final : public PoissonSolverBase<Dim> {
 public:
  explicit MgPcg(const PoissonParams& p) : PoissonSolverBase<Dim>(p, 2000), smoothing_(p.smoothing) {}
  void setup(const PoissonLevel<Dim>& A) override {
    mg_.build(A, smoothing_);
    ready_ = &A;
  }
  PoissonStats solve(const PoissonLevel<Dim>& A, const Vector& b, Vector& x, const PoissonMonitor& monitor) override {
    if (ready_ != &A) setup(A);
    return pcg(A, b, x, this->tolerance_, this->max_iterations_, work_,
               [&](const std::vector<double>& r, std::vector<double>& z) { mg_.vcycle(r, z); }, monitor);
  }

 private:
  int smoothing_;
  Multigrid<Dim> mg_;
  const PoissonLevel<Dim>* ready_ = nullptr;
  PcgWork work_;
};

}  // namespace lumiflow::euler::detail
