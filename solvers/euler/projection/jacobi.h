// Damped Jacobi: x += ω D⁻¹ (b − A x), ω = 2/3 by default; stops on ‖r‖/‖b‖ ≤ tolerance.
// The textbook baseline (and the classic multigrid smoother); converges in O(N²) sweeps.
#pragma once
#include "euler/projection/poisson_solver_base.h"

namespace lumiflow::euler::detail {

template <int Dim>
class DampedJacobi final : public PoissonSolverBase<Dim> {
 public:
  explicit DampedJacobi(const PoissonParams& p)
      : PoissonSolverBase<Dim>(p, 20000), omega_(p.omega > 0 ? p.omega : 2.0 / 3.0) {}
  PoissonStats solve(const PoissonLevel<Dim>& A, const Vector& b, Vector& x, const PoissonMonitor& monitor) override {
    PoissonStats s;
    const double nb = norm2(b);
    if (solved_zero_rhs(nb, x, s)) return s;
    std::vector<double> r = A.vector();
    for (int k = 0;; ++k) {
      A.residual(b, x, r);
      const double rel = norm2(r) / nb;
      if (k > 0 && monitor) monitor(k, rel);
      if (rel <= this->tolerance_) { s.converged = true; break; }
      if (k == this->max_iterations_) break;
      maybe_parallel_for(A.size, A.size, [&](std::ptrdiff_t c) { x[c] += omega_ * A.inv_diag[c] * r[c]; });
      s.iterations = k + 1;
    }
    s.relative_residual = relative_residual(A, b, x);
    return s;
  }

 private:
  double omega_;
};

}  // namespace lumiflow::euler::detail
