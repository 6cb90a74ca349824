# SPH suites: unit (neighbour search, kernels, EOS, parameters, the particle splatter, hostile
# parameters and blow-up detection),
# physics (solver oracles, and the fused end-of-step loop against its plain passes).
lumiflow_add_test_suite(lumiflow_sph_unit_tests unit
  neighbors_test.cpp kernels_test.cpp eos_test.cpp
  LINKS lumiflow_sph)
# Parameters and hostile input through the drivers' readers, and the particle renders.
lumiflow_add_test_suite(lumiflow_sph_driver_tests unit
  params_test.cpp particle_render_test.cpp robustness_test.cpp pressure_params_test.cpp
  LINKS lumiflow_sph_drivers)
lumiflow_add_test_suite(lumiflow_sph_physics_tests physics
  wcsph_test.cpp hydrostatic_test.cpp integrate_test.cpp incompressible_test.cpp incompressible_tank3d_test.cpp
  LINKS lumiflow_sph)
