# SPH suites: unit (neighbour search, kernels, EOS, parameters, the particle splatter, hostile
# parameters and blow-up detection),
# physics (solver oracles, and the fused end-of-step loop against its plain passes).
lumiflow_add_test_suite(lumiflow_sph_unit_tests unit
  neighbors_test.cpp kernels_test.cpp eos_test.cpp
  LINKS lumiflow_sph)
# Parameters and hostile input through the drivers' readers, and the particle renders.
lumiflow_add_test_suite(lumiflow_sph_driver_tests unit
  params_test.cpp particle_render_test.cpp robustness_test.cpp pressure_params_test.cpp
  scene_overrides_test.cpp
  LINKS lumiflow_sph_drivers)
lumiflow_add_test_suite(lumiflow_sph_physics_tests physics
  wcsph_test.cpp hydrostatic_test.cpp integrate_test.cpp incompressible_test.cpp incompressible_tank3d_test.cpp
  LINKS lumiflow_sph)
# The SPH studies' inputs: the dam break's column shape, the measured front and its error,
# the stability map's cells.
lumiflow_add_test_suite(lumiflow_sph_study_tests unit
  dam_column_test.cpp front_reference_test.cpp stability_map_test.cpp
  LINKS lumiflow_sph_drivers)
# Periodic boundaries: the neighbour grid's wrapped cells and minimum images, WCSPH in a periodic box.
lumiflow_add_test_suite(lumiflow_sph_periodic_tests unit
  periodic_neighbors_test.cpp periodic_wcsph_test.cpp
  LINKS lumiflow_sph)
# The viscosity models against the Couette and Poiseuille start-up flows (a few seconds each),
# and the finer and 3D runs of the same oracle (slow).
lumiflow_add_test_suite(lumiflow_sph_viscosity_tests physics
  viscosity_series_test.cpp viscosity_flow_test.cpp
  LINKS lumiflow_sph)
lumiflow_add_test_suite(lumiflow_sph_viscosity_slow_tests slow
  viscosity_flow_slow_test.cpp
  LINKS lumiflow_sph)
# The neighbour grid's rebuild (bounding box and parallel counting sort) against a serial stable
# sort and brute force, for many sizes and thread counts.
lumiflow_add_test_suite(lumiflow_sph_grid_tests unit
  grid_rebuild_test.cpp
  LINKS lumiflow_sph)
# The incompressible solvers' pass over the rows (pair gradients, density, stiffness
# denominators) against the separate passes it replaces.
lumiflow_add_test_suite(lumiflow_sph_pair_gradients_tests unit
  pair_gradients_test.cpp
  LINKS lumiflow_sph)
