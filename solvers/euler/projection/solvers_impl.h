// Constructors of the individual Poisson solvers (one file each); use make_poisson_solver.
#pragma once
#include <memory>

#include "euler/projection/poisson_solver.h"

namespace lumiflow::euler::detail {

template <int Dim> std::unique_ptr<PoissonSolver<Dim>> make_seed_jacobi(const PoissonParams& p);
template <int Dim> std::unique_ptr<PoissonSolver<Dim>> make_jacobi(const PoissonParams& p);
template <int Dim> std::unique_ptr<PoissonSolver<Dim>> make_sor(const PoissonParams& p, bool gauss_seidel);
template <int Dim> std::unique_ptr<PoissonSolver<Dim>> make_cg(const PoissonParams& p);
template <int Dim> std::unique_ptr<PoissonSolver<Dim>> make_mic_pcg(const PoissonParams& p);
template <int Dim> std::unique_ptr<PoissonSolver<Dim>> make_mgpcg(const PoissonParams& p);

inline int iteration_limit(const PoissonParams& p, int fallback) { return p.max_iterations > 0 ? p.max_iterations : fallback; }

}  // namespace lumiflow::euler::detail
