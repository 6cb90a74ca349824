# Euler (grid smoke) suites: unit = grid pieces, the multigrid transfers against their
# definition, hostile parameters and blow-up detection;
# physics = analytic oracles of the Poisson solvers, the projection, advection, the full smoke
# step, the period-2 stripes under the plate and the volume rendering.
lumiflow_add_test_suite(lumiflow_euler_unit_tests unit
  grid_test.cpp
  multigrid_transfer_test.cpp
  LINKS lumiflow_euler)
# Hostile parameters through the drivers' readers, and the volume rendering of a grid.
lumiflow_add_test_suite(lumiflow_euler_driver_tests unit
  robustness_test.cpp
  cost_accuracy_params_test.cpp
  scene_overrides_test.cpp
  LINKS lumiflow_euler_drivers)
lumiflow_add_test_suite(lumiflow_euler_physics_tests physics
  poisson_test.cpp
  projection_test.cpp
  advection_test.cpp
  smoke_test.cpp
  stripes_test.cpp
  volume_render_test.cpp
  rotation_test.cpp
  scalar_advection_test.cpp
  refinement_test.cpp
  LINKS lumiflow_euler lumiflow_view)
