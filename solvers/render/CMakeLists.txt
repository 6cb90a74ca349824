# lumiflow_render: ray tracing.
#   optics/       reflection, refraction, Fresnel formulas
#   geometry/     rays, primitives and their intersections, the SAH BVH
#   scene/        camera, materials, lights, scene JSON reader, NRenderer .scn importer
#   sampling/     hemisphere samplers and frames
#   integrators/  ray cast, Whitted, path tracer, Russian roulette, the tile loop
#   experiments/  the solver drivers the harness runs
add_library(lumiflow_render
  geometry/bvh.cpp
  scene/scene.cpp
  scene/scene_json.cpp
  scene/scn_importer.cpp
  integrators/ray_cast.cpp
  integrators/whitted.cpp
  integrators/path_tracer.cpp
  integrators/render.cpp
  experiments/fresnel_curve.cpp
  experiments/render_image.cpp
  experiments/dielectric_compare.cpp
  experiments/roulette_study.cpp
  experiments/integrator_compare.cpp
  register.cpp)
target_link_libraries(lumiflow_render PUBLIC lumiflow_core lumiflow_harness)
