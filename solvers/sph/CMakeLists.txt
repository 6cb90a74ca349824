# lumiflow_sph: particle fluids. One folder per method:
#   particles/  structure-of-arrays particle storage
#   neighbors/  uniform-grid neighbour search (counting sort)
#   kernels/    poly6, spiky, viscosity (Müller 2003), cubic spline, Wendland C2
#   eos/        Tait equation of state
#   boundary/   wall particles (Akinci 2012)
#   scene/      fluid blocks to particles
#   wcsph/      the weakly compressible SPH solver (Becker & Teschner 2007; seed §三(三)–(六))
#   experiments/ the solver drivers the harness runs
add_library(lumiflow_sph
  register.cpp
  wcsph/wcsph.cpp
  wcsph/wcsph_params.cpp
  experiments/wcsph_run.cpp
  experiments/particle_render.cpp
  experiments/wcsph_stability.cpp
  experiments/wcsph_threads.cpp)
# lumiflow_render: the 3D particle renders use the renderer's camera.
target_link_libraries(lumiflow_sph PUBLIC lumiflow_core lumiflow_harness lumiflow_render)
