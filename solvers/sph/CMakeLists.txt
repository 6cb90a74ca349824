# lumiflow_sph
add_library(lumiflow_sph
  register.cpp)
target_link_libraries(lumiflow_sph PUBLIC lumiflow_core lumiflow_harness)
