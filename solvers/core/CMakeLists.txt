# lumiflow_core: math, random numbers, images, parameter reading, atomic files, hashing.
add_library(lumiflow_core
  atomic_file.cpp
  csv.cpp
  image.cpp
  json_file.cpp
  param_reader.cpp
  sha256.cpp)
target_include_directories(lumiflow_core PUBLIC ${PROJECT_SOURCE_DIR}/solvers)
target_include_directories(lumiflow_core SYSTEM PRIVATE ${STB_INCLUDE_DIR})
target_link_libraries(lumiflow_core PUBLIC nlohmann_json::nlohmann_json fmt::fmt OpenMP::OpenMP_CXX Eigen3::Eigen)
