// Preconditioned conjugate gradients (Hestenes–Stiefel; Saad, "Iterative Methods for Sparse
// Linear Systems" Alg. 9.1) on a PoissonLevel, with a preconditioner z = M⁻¹ r given as a
// callable. Stops when the recurrence residual ‖r‖/‖b‖ ≤ tolerance; the reported residual is
// recomputed from x. For singular (pure Neumann) systems b must lie in the range of A
// (the projection removes the mean per fluid region); r then stays in the range, and any
// null-space component the preconditioner adds to x is a constant pressure offset.
#pragma once
#include <algorithm>

#include "euler/projection/poisson_solver.h"

namespace lumiflow::euler::detail {

struct PcgWork {
  std::vector<double> r, z, d, q;
};

template <int Dim, class Precondition>
PoissonStats pcg(const PoissonLevel<Dim>& A, const std::vector<double>& b, std::vector<double>& x, double tol,
                 int max_it, PcgWork& w, Precondition&& precondition, const PoissonMonitor& monitor) {
  PoissonStats s;
  const double nb = norm2(b);
  if (solved_zero_rhs(nb, x, s)) return s;
  for (auto* v : {&w.r, &w.z, &w.d, &w.q})
    if (v->size() != static_cast<std::size_t>(A.size)) v->assign(static_cast<std::size_t>(A.size), 0.0);
  A.residual(b, x, w.r);
  double rel = norm2(w.r) / nb;
  if (rel <= tol) s.converged = true;
  if (!s.converged) {
    precondition(w.r, w.z);
    copy_vector(w.z, w.d);
    double rz = dot(w.r, w.z);
    const std::ptrdiff_t n = A.size;
    while (s.iterations < max_it) {
      A.apply(w.d, w.q);
      const double dq = dot(w.d, w.q);
      if (!(dq > 0)) break;  // breakdown (A d = 0): nothing more to gain
      const double alpha = rz / dq;
      const double rr = blocked_sum(n, [&](std::ptrdiff_t i) {
        x[i] += alpha * w.d[i];
        w.r[i] -= alpha * w.q[i];
        return w.r[i] * w.r[i];
      });
      ++s.iterations;
      rel = std::sqrt(rr) / nb;
      if (monitor) monitor(s.iterations, rel);
      if (rel <= tol) { s.converged = true; break; }
      precondition(w.r, w.z);
      const double rz_new = dot(w.r, w.z);
      const double beta = rz_new / rz;
      rz = rz_new;
      maybe_parallel_for(n, n, [&](std::ptrdiff_t i) { w.d[i] = w.z[i] + beta * w.d[i]; });
    }
  }
  A.residual(b, x, w.q);  // the true residual, recomputed from x (w.q is free now)
  s.relative_residual = norm2(w.q) / nb;
  s.converged = s.relative_residual <= tol;
  return s;
}

}  // namespace lumiflow::euler::detail
