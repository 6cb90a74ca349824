// Red–black Gauss–Seidel (ω = 1) and successive over-relaxation (ω = 2/(1 + sin(π/N)), the
// optimum for the model problem on N cells per axis). One iteration = a red and a black
// half sweep, in one pass over memory (PoissonLevel::gauss_seidel_sweep); the cells of a
// colour are independent, so results do not depend on the thread count. The residual is
// checked every 10 iterations (every iteration when a monitor is attached), so the reported
// count is a multiple of 10.
#pragma once
#include <cmath>
#include <numbers>

#include "euler/projection/poisson_solver_base.h"

namespace lumiflow::euler::detail {

// kGaussSeidel: ω = 1 (rbgs) instead of the over-relaxed ω (sor).
template <int Dim, bool kGaussSeidel>
class RedBlackSor final : public PoissonSolverBase<Dim> {
 public:
  explicit RedBlackSor(const PoissonParams& p) : PoissonSolverBase<Dim>(p, 20000), omega_param_(p.omega) {}
  void setup(const PoissonLevel<Dim>& A) override {
    int nmax = 1;
    for (int a = 0; a < Dim; ++a) nmax = std::max(nmax, A.n[a]);
    omega_ = kGaussSeidel ? 1.0 : (omega_param_ > 0 ? omega_param_ : 2.0 / (1.0 + std::sin(std::numbers::pi / nmax)));
  }
  PoissonStats solve(const PoissonLevel<Dim>& A, const Vector& b, Vector& x, const PoissonMonitor& monitor) override {
    if (omega_ == 0) setup(A);
    PoissonStats s;
    const double nb = norm2(b);
    if (solved_zero_rhs(nb, x, s)) return s;
    const int check = monitor ? 1 : 10;
    if (relative_residual(A, b, x) <= this->tolerance_) { s.converged = true; }
    while (!s.converged && s.iterations < this->max_iterations_) {
      A.gauss_seidel_sweep(b, x, 0, omega_);
      ++s.iterations;
      if (s.iterations % check == 0 || s.iterations == this->max_iterations_) {
        const double rel = relative_residual(A, b, x);
        if (monitor) monitor(s.iterations, rel);
        s.converged = rel <= this->tolerance_;
      }
    }
    s.relative_residual = relative_residual(A, b, x);
    return s;
  }

 private:
  double omega_param_;
  double omega_ = 0.0;
};

template <int Dim>
using RedBlackGaussSeidel = RedBlackSor<Dim, true>;
template <int Dim>
using SuccessiveOverRelaxation = RedBlackSor<Dim, false>;

}  // namespace lumiflow::euler::detail
