#include "euler/projection/poisson_solver.h"

#include <algorithm>

#include "euler/projection/solvers_impl.h"

namespace lumiflow::euler {

const std::vector<std::string>& poisson_solver_names() {
  static const std::vector<std::string> names = {"seed_jacobi", "jacobi", "rbgs", "sor", "cg", "mic_pcg", "mgpcg"};
  return names;
}

void PoissonParams::read(ParamReader& r) {
  r.get("solver", solver).get("tolerance", tolerance).get_in("max_iterations", max_iterations, 0, 1000000);
  r.get("omega", omega);
  r.get("smoothing", smoothing);
  const auto& names = poisson_solver_names();
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + ("\"" + n + "\"");
  r.check("solver", std::find(names.begin(), names.end(), solver) != names.end(), "one of " + list);
  r.check("tolerance", tolerance > 0 && tolerance < 1, "a relative residual in (0, 1)");
  r.check("omega", omega >= 0 && omega < 2, "a relaxation factor in (0, 2), or 0 for the default");
  r.check("smoothing", smoothing >= 1 && smoothing <= 8, "1 to 8 sweeps");
}

template <int Dim>
std::unique_ptr<PoissonSolver<Dim>> make_poisson_solver(const PoissonParams& p) {
  if (p.solver == "seed_jacobi") return detail::make_seed_jacobi<Dim>(p);
  if (p.solver == "jacobi") return detail::make_jacobi<Dim>(p);
  if (p.solver == "rbgs") return detail::make_sor<Dim>(p, true);
  if (p.solver == "sor") return detail::make_sor<Dim>(p, false);
  if (p.solver == "cg") return detail::make_cg<Dim>(p);
  if (p.solver == "mic_pcg") return detail::make_mic_pcg<Dim>(p);
  if (p.solver == "mgpcg") return detail::make_mgpcg<Dim>(p);
  throw ParamError("/solver", "unknown Poisson solver \"" + p.solver + "\"");
}

template std::unique_ptr<PoissonSolver<2>> make_poisson_solver<2>(const PoissonParams&);
template std::unique_ptr<PoissonSolver<3>> make_poisson_solver<3>(const PoissonParams&);

}  // namespace lumiflow::euler
