# lumiflow_euler: grid smoke. grid/ (MAC grid, fields, interpolation), projection/ (Poisson
# system and one file per Poisson solver, the projection), advection/, smoke/ (the stepper and
# scenes), experiments/ (the solver drivers the harness runs).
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
  smoke/smoke_solver.cpp
  experiments/smoke_driver.cpp
  experiments/poisson_scaling.cpp
  register.cpp)
target_link_libraries(lumiflow_euler PUBLIC lumiflow_core lumiflow_harness)
