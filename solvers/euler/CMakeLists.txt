# lumiflow_euler
add_library(lumiflow_euler
  register.cpp)
target_link_libraries(lumiflow_euler PUBLIC lumiflow_core lumiflow_harness)
