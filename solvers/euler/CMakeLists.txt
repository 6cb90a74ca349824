# lumiflow_euler: grid smoke. grid/ (MAC grid, fields, interpolation), projection/ (Poisson
# system and one file per Poisson solver, the projection), advection/, smoke/ (the stepper and
# scenes); drivers/ (lumiflow_euler_drivers: the solvers the harness runs).
add_library(lumiflow_euler
  projection/poisson_solver.cpp
  projection/seed_jacobi.cpp
  projection/jacobi.cpp
  projection/sor.cpp
  projection/cg.cpp
  projection/mic_pcg.cpp
  projection/multigrid.cpp
  projection/mgpcg.cpp
  projection/projection.cpp
  smoke/smoke_solver.cpp)
target_link_libraries(lumiflow_euler PUBLIC lumiflow_core)

# lumiflow_view: the volume rendering of the 3D experiments.
lumiflow_add_drivers(lumiflow_euler_drivers lumiflow_euler
  drivers/smoke_driver.cpp
  drivers/poisson_scaling.cpp
  drivers/register.cpp)
target_link_libraries(lumiflow_euler_drivers PUBLIC lumiflow_view)
