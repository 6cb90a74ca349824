# lumiflow_render: ray tracing. optics/ holds the reflection/refraction/Fresnel formulas,
# experiments/ the solver drivers the harness runs.
add_library(lumiflow_render
  experiments/fresnel_curve.cpp
  register.cpp)
target_link_libraries(lumiflow_render PUBLIC lumiflow_core lumiflow_harness)
