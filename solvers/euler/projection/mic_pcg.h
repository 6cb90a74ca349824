// CG preconditioned with modified incomplete Cholesky MIC(0), Bridson (2015) §5.3.2:
//   e_c = A_cc − Σ_a (A_{c−a,c} E_{c−a})² − τ Σ_a A_{c−a,c} (Σ_{b≠a} A_{c−a,c−a+b}) E_{c−a}²
//   E_c = 1/√e_c, with e_c replaced by A_cc when e_c < σ A_cc,  τ = 0.97, σ = 0.25.
// The triangular solves run in lexicographic order and are sequential (they are the reason
// MIC(0) does not speed up with threads); the result does not depend on the thread count.
#pragma once
#include <cmath>

#include "euler/projection/pcg.h"
#include "euler/projection/poisson_solver_base.h"

namespace lumiflow::euler::detail {

template <int Dim>
class MicPcg final : public PoissonSolverBase<Dim> {
 public:
  static constexpr double kTau = 0.97, kSigma = 0.25;
  explicit MicPcg(const PoissonParams& p) : PoissonSolverBase<Dim>(p, 2000) {}

  void setup(const PoissonLevel<Dim>& A) override {
    precon_.assign(static_cast<std::size_t>(A.size), 0.0);
    for (std::ptrdiff_t r = 0; r < A.rows(); ++r) {
      const std::ptrdiff_t base = A.row_base[static_cast<std::size_t>(r)];
      for (std::ptrdiff_t c = base; c < base + A.n[0]; ++c) {
        if (A.diag[c] <= 0) continue;
        double e = A.diag[c];
        for (int a = 0; a < Dim; ++a) {
          const std::ptrdiff_t m = c - A.stride[a];
          const double l = A.cp[a][m] * precon_[m];
          e -= l * l;
          double other = 0.0;
          for (int b = 0; b < Dim; ++b)
            if (b != a) other += A.cp[b][m];
          e -= kTau * A.cp[a][m] * other * precon_[m] * precon_[m];
        }
        if (e < kSigma * A.diag[c]) e = A.diag[c];
        precon_[c] = 1.0 / std::sqrt(e);
      }
    }
    ready_ = &A;
  }

  PoissonStats solve(const PoissonLevel<Dim>& A, const Vector& b, Vector& x, const PoissonMonitor& monitor) override {
    if (ready_ != &A || precon_.size() != static_cast<std::size_t>(A.size)) setup(A);
    q_.assign(static_cast<std::size_t>(A.size), 0.0);
    auto apply = [&](const std::vector<double>& r, std::vector<double>& z) {
      // Solve L q = r (forward), then Lᵀ z = q (backward).
      for (std::ptrdiff_t row = 0; row < A.rows(); ++row) {
        const std::ptrdiff_t base = A.row_base[static_cast<std::size_t>(row)];
        for (std::ptrdiff_t c = base; c < base + A.n[0]; ++c) {
          double t = r[c];
          for (int a = 0; a < Dim; ++a) {
            const std::ptrdiff_t m = c - A.stride[a];
            t += A.cp[a][m] * precon_[m] * q_[m];
          }
          q_[c] = t * precon_[c];
        }
      }
      for (std::ptrdiff_t row = A.rows() - 1; row >= 0; --row) {
        const std::ptrdiff_t base = A.row_base[static_cast<std::size_t>(row)];
        for (std::ptrdiff_t c = base + A.n[0] - 1; c >= base; --c) {
          double t = q_[c];
          for (int a = 0; a < Dim; ++a) t += A.cp[a][c] * precon_[c] * z[c + A.stride[a]];
          z[c] = t * precon_[c];
        }
      }
    };
    return pcg(A, b, x, this->tolerance_, this->max_iterations_, work_, apply, monitor);
  }

 private:
  std::vector<double> precon_, q_;
  const PoissonLevel<Dim>* ready_ = nullptr;
  PcgWork work_;
};

}  // namespace lumiflow::euler::detail
