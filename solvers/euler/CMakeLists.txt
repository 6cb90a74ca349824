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
  experiments/volume_render.cpp
  experiments/poisson_scaling.cpp
  register.cpp)
# lumiflow_render: the volume rendering of the 3D experiments uses the renderer's camera.
target_link_libraries(lumiflow_euler PUBLIC lumiflow_core lumiflow_harness lumiflow_render)
