// Red–black Gauss–Seidel (ω = 1) and successive over-relaxation (ω = 2/(1 + sin(π/N)), the
// optimum for the model problem on N cells per axis). One iteration = a red and a black
// half sweep, in one pass over memory (PoissonLevel::gauss_seidel_sweep); the cells of a
// colour are independent, so results do not depend on the thread count. The residual is
// checked every 10 iterations (every iteration when a monitor is attached), so the reported
// count is a multiple of 10.
#include <cmath>
#include <numbers>

#include "euler/projection/solvers_impl.h"

namespace lumiflow::euler::detail {
namespace {

template <int Dim>
class RedBlackSor final : public PoissonSolver<Dim> {
 public:
  RedBlackSor(const PoissonParams& p, bool gauss_seidel)
      : gs_(gauss_seidel), tol_(p.tolerance), max_it_(iteration_limit(p, 20000)), omega_param_(p.omega) {}
  std::string name() const override { return gs_ ? "rbgs" : "sor"; }
  void setup(const PoissonLevel<Dim>& A) override {
    int nmax = 1;
    for (int a = 0; a < Dim; ++a) nmax = std::max(nmax, A.n[a]);
    omega_ = gs_ ? 1.0 : (omega_param_ > 0 ? omega_param_ : 2.0 / (1.0 + std::sin(std::numbers::pi / nmax)));
  }
  PoissonStats solve(const PoissonLevel<Dim>& A, const std::vector<double>& b, std::vector<double>& x,
                     const PoissonMonitor& monitor) override {
    if (omega_ == 0) setup(A);
    PoissonStats s;
    const double nb = norm2(b);
    if (solved_zero_rhs(nb, x, s)) return s;
    const int check = monitor ? 1 : 10;
    if (relative_residual(A, b, x) <= tol_) { s.converged = true; }
    while (!s.converged && s.iterations < max_it_) {
      A.gauss_seidel_sweep(b, x, 0, omega_);
      ++s.iterations;
      if (s.iterations % check == 0 || s.iterations == max_it_) {
        const double rel = relative_residual(A, b, x);
        if (monitor) monitor(s.iterations, rel);
        s.converged = rel <= tol_;
      }
    }
    s.relative_residual = relative_residual(A, b, x);
    return s;
  }

 private:
  bool gs_;
  double tol_;
  int max_it_;
  double omega_param_;
  double omega_ = 0.0;
};

}  // namespace

template <int Dim>
std::unique_ptr<PoissonSolver<Dim>> make_sor(const PoissonParams& p, bool gauss_seidel) {
  return std::make_unique<RedBlackSor<Dim>>(p, gauss_seidel);
}
template std::unique_ptr<PoissonSolver<2>> make_sor<2>(const PoissonParams&, bool);
template std::unique_ptr<PoissonSolver<3>> make_sor<3>(const PoissonParams&, bool);

}  // namespace lumiflow::euler::detail
