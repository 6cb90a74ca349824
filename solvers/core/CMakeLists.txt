# lumiflow_core: vectors, random numbers, images, strict parameter reading, bounded JSON and
# file reading, deterministic parallel loops. Everything else builds on it; it depends on no
# other lumiflow library.
add_library(lumiflow_core
  csv.cpp
  image.cpp
  json_file.cpp
  json_overrides.cpp
  param_docs.cpp
  param_reader.cpp
  read_file.cpp
  thread_pool.cpp)
target_include_directories(lumiflow_core PUBLIC ${PROJECT_SOURCE_DIR}/solvers)
target_include_directories(lumiflow_core SYSTEM PRIVATE ${STB_INCLUDE_DIR})
target_link_libraries(lumiflow_core PUBLIC nlohmann_json::nlohmann_json fmt::fmt Threads::Threads Eigen3::Eigen)
