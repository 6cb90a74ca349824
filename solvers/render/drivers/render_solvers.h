// The render family's solver entries (one function per experiment driver).
#pragma once
#include "harness/solver.h"

namespace lumiflow::render {
harness::SolverInfo fresnel_curve_solver();
harness::SolverInfo render_image_solver();
harness::SolverInfo dielectric_compare_solver();
harness::SolverInfo roulette_study_solver();
harness::SolverInfo integrator_compare_solver();
harness::SolverInfo render_vs_reference_solver();
}  // namespace lumiflow::render
