# The `lumiflow` command line (build/bin/lumiflow).
add_library(lumiflow_solvers register_solvers.cpp)
target_link_libraries(lumiflow_solvers PUBLIC lumiflow_render_drivers lumiflow_euler_drivers lumiflow_sph_drivers)

add_executable(lumiflow main.cpp param_listing.cpp)
target_link_libraries(lumiflow PRIVATE lumiflow_solvers)
target_compile_definitions(lumiflow PRIVATE LUMIFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
