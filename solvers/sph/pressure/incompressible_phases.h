// The phases DFSPH and IISPH share around their pressure solves, on the shared FluidState:
//
//   compute_non_pressure_accelerations  a_i = g + viscosity (seed Eq. (22) / m or Müller 2003
//                                       Eq. (14), as WCSPH) − damping v_i
//   incompressible_time_step            fixed dt, or the CFL rule of pressure_solve_params.h
//   advance_positions                   x ← x + dt v (the velocity after the pressure solve),
//                                       the blow-up checks of the integrated state, then the
//                                       wall rule of `walls` (as WCSPH's end of step)
#pragma once
#include <cstdint>

#include "sph/fluid/fluid_state.h"
#include "sph/pressure/pressure_solve_params.h"

namespace lumiflow::sph {

// Throws BlowUpError(step, "non_pressure_forces", ...) for a non-finite acceleration.
template <int Dim>
void compute_non_pressure_accelerations(FluidState<Dim>& s, std::int64_t step);

// dt = clamp(cfl · spacing / v_max, dt_min, dt) with v_max = max_i |v_i + dt a_i| (a: the
// non-pressure accelerations); dt when time_step is "fixed" or nothing moves.
template <int Dim>
double incompressible_time_step(const FluidState<Dim>& s, const PressureSolveParams& q);

// Throws BlowUpError(step, "integrate", ...) as FluidState::check_integrated_state.
template <int Dim>
void advance_positions(FluidState<Dim>& s, double dt, std::int64_t step);

}  // namespace lumiflow::sph
