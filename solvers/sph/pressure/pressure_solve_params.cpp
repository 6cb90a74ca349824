#include "sph/pressure/pressure_solve_params.h"

namespace lumiflow::sph {

void PressureSolveParams::read_fields(ParamReader& r) {
  r.document(kPressureSolveDocs);
  r.get("density_tolerance", density_tolerance).get("divergence_tolerance", divergence_tolerance);
  r.get("max_iterations", max_iterations).get("max_divergence_iterations", max_divergence_iterations);
  r.get("warm_start", warm_start).get("warm_start_factor", warm_start_factor).get("omega", omega).get("dt_min", dt_min);
  r.get("density_relaxation", density_relaxation);
}

void PressureSolveParams::validate(const ParamReader& r, const WcsphParams& scene) const {
  r.check("density_tolerance", density_tolerance > 0 && density_tolerance <= 0.1,
          "a positive density tolerance of at most 0.1 (a fraction of rho0: 1e-4 = 0.01 %)");
  r.check("divergence_tolerance", divergence_tolerance > 0 && divergence_tolerance <= 0.1,
          "a positive divergence tolerance of at most 0.1 (a fraction of rho0 per step: 1e-3 = 0.1 %)");
  r.check("max_iterations", max_iterations >= 1 && max_iterations <= 100000, "an iteration cap of 1 to 100000");
  r.check("max_divergence_iterations", max_divergence_iterations >= 1 && max_divergence_iterations <= 100000,
          "an iteration cap of 1 to 100000");
  r.check("warm_start_factor", warm_start_factor > 0 && warm_start_factor <= 1, "a warm-start fraction in (0, 1]");
  r.check("omega", omega > 0 && omega <= 1, "a relaxation factor in (0, 1]");
  r.check("density_relaxation", density_relaxation > 0 && density_relaxation < 2,
          "a relaxation factor in (0, 2)");
  r.check("dt_min", dt_min > 0 && dt_min <= scene.dt, "a positive shortest time step of at most dt");
}

}  // namespace lumiflow::sph
