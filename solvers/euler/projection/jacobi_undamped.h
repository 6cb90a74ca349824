// The seed report's Jacobi iteration, eq. (13)-(14), exactly as written:
//   p_new = (b + Σ_{valid neighbours} p) / (number of valid neighbours),  b = −(ρΔx²/Δt)∇·u
// with at most `max_iterations` (default 50) sweeps, stopping when the largest update
// |p_new − p| over the fluid cells falls below 1e-6 (the report's "maximum residual").
#pragma once
#include <algorithm>
#include <cmath>

#include "euler/projection/poisson_solver_base.h"

namespace lumiflow::euler::detail {

template <int Dim>
class JacobiUndamped final : public PoissonSolverBase<Dim> {
 public:
  static constexpr double kUpdateTolerance = 1e-6;  // eq. (14) text: "残差最大不能大于 1e-6"
  explicit JacobiUndamped(const PoissonParams& p) : PoissonSolverBase<Dim>(p, 50) {}
  PoissonStats solve(const PoissonLevel<Dim>& A, const Vector& b, Vector& x, const PoissonMonitor& monitor) override {
    std::vector<double> next = x;
    PoissonStats s;
    const typename PoissonLevel<Dim>::Stencil st(A);
    for (int k = 0; k < this->max_iterations_; ++k) {
      const double* xp = x.data();
      std::vector<double> row_max(static_cast<std::size_t>(A.rows()), 0.0);
      A.for_rows([&](std::ptrdiff_t r, std::ptrdiff_t base) {
        double m = 0.0;
        for (std::ptrdiff_t c = base; c < base + A.n[0]; ++c) {
          if (A.diag[c] <= 0) continue;
          next[c] = (b[c] + st.sum(xp, c)) * A.inv_diag[c];
          m = std::max(m, std::abs(next[c] - xp[c]));
        }
        row_max[static_cast<std::size_t>(r)] = m;
      });
      x.swap(next);
      s.iterations = k + 1;
      if (monitor) monitor(s.iterations, relative_residual(A, b, x));
      if (*std::max_element(row_max.begin(), row_max.end()) < kUpdateTolerance) {
        s.converged = true;
        break;
      }
    }
    s.relative_residual = relative_residual(A, b, x);
    return s;
  }

};

}  // namespace lumiflow::euler::detail
