// Damped Jacobi: x += ω D⁻¹ (b − A x), ω = 2/3 by default; stops on ‖r‖/‖b‖ ≤ tolerance.
// The textbook baseline (and the classic multigrid smoother); converges in O(N²) sweeps.
#include "euler/projection/solvers_impl.h"

namespace lumiflow::euler::detail {
namespace {

template <int Dim>
class DampedJacobi final : public PoissonSolver<Dim> {
 public:
  explicit DampedJacobi(const PoissonParams& p)
      : tol_(p.tolerance), max_it_(iteration_limit(p, 20000)), omega_(p.omega > 0 ? p.omega : 2.0 / 3.0) {}
  std::string name() const override { return "jacobi"; }
  void setup(const PoissonLevel<Dim>&) override {}
  PoissonStats solve(const PoissonLevel<Dim>& A, const std::vector<double>& b, std::vector<double>& x,
                     const PoissonMonitor& monitor) override {
    PoissonStats s;
    const double nb = norm2(b);
    if (solved_zero_rhs(nb, x, s)) return s;
    std::vector<double> r = A.vector();
    for (int k = 0;; ++k) {
      A.residual(b, x, r);
      const double rel = norm2(r) / nb;
      if (k > 0 && monitor) monitor(k, rel);
      if (rel <= tol_) { s.converged = true; break; }
      if (k == max_it_) break;
      maybe_parallel_for(A.size, A.size, [&](std::ptrdiff_t c) { x[c] += omega_ * A.inv_diag[c] * r[c]; });
      s.iterations = k + 1;
    }
    s.relative_residual = relative_residual(A, b, x);
    return s;
  }

 private:
  double tol_;
  int max_it_;
  double omega_;
};

}  // namespace

template <int Dim>
std::unique_ptr<PoissonSolver<Dim>> make_jacobi(const PoissonParams& p) {
  return std::make_unique<DampedJacobi<Dim>>(p);
}
template std::unique_ptr<PoissonSolver<2>> make_jacobi<2>(const PoissonParams&);
template std::unique_ptr<PoissonSolver<3>> make_jacobi<3>(const PoissonParams&);

}  // namespace lumiflow::euler::detail
