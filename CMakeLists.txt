# lumiflow: an experiment harness and test oracle for classic graphics algorithms.
#
# Layers, each a CMake library that links only the layers below it (the build enforces it: a
# family library cannot even find a harness header):
#   solvers/core              lumiflow_core     math, random numbers, images, parameter reading
#   solvers/view              lumiflow_view     rays, the camera, volume and particle renders
#   solvers/render|euler|sph  lumiflow_<family> ray tracing, grid smoke, particle fluids
#   harness                   lumiflow_harness  specs, sweeps, run store, goldens (needs core only)
#   solvers/<family>/drivers  lumiflow_<family>_drivers  a family's solvers as the harness runs them
#   app                       lumiflow          the command line and the registry of all drivers
#   tests, bench              GoogleTest suites (ctest) and Google Benchmark programs
cmake_minimum_required(VERSION 3.25)
project(lumiflow VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(LUMIFLOW_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LUMIFLOW_BUILD_TESTS "Build the GoogleTest suites" ON)
option(LUMIFLOW_BUILD_BENCH "Build the Google Benchmark programs" ON)

# Numerics: no fast-math, and no FMA contraction, so that results are the same bits
# whatever the compiler decides to fuse (determinism across builds of the same source).
add_compile_options(-Wall -Wextra -ffp-contract=off -fno-fast-math)
# GCC 12 reports false positives of these two inside nlohmann-json and libstdc++ headers.
add_compile_options(-Wno-maybe-uninitialized -Wno-restrict)
# Vector width: the build machine's own instruction set (AVX2/AVX-512 where it has them), as
# every build here runs where it was built. Results are the same bits either way: with no
# contraction and no fast-math each lane does the IEEE operations the scalar code does, and
# the goldens pass on both (checked when this option came in: every output file of the shipped
# experiments was identical). The wide BVH is 8-wide with AVX, 4-wide without.
option(LUMIFLOW_NATIVE "Compile for the build machine's CPU (-march=native)" ON)
if(LUMIFLOW_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native LUMIFLOW_HAS_MARCH_NATIVE)
  if(LUMIFLOW_HAS_MARCH_NATIVE)
    add_compile_options(-march=native)
  endif()
endif()
if(LUMIFLOW_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
# The loops run on lumiflow's own thread pool (solvers/core/thread_pool.h), not on OpenMP.
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_path(VALIJSON_INCLUDE_DIR valijson/validator.hpp REQUIRED)
find_path(STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
# Debian's Python modules (pandas, matplotlib) import only under the system interpreter.
set(LUMIFLOW_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with pandas and matplotlib")

include(cmake/BuildInfo.cmake)
include(cmake/EmbedFiles.cmake)

# A family's drivers: the family's library and the harness, nothing more.
function(lumiflow_add_drivers name family_library)
  add_library(${name} ${ARGN})
  target_link_libraries(${name} PUBLIC ${family_library} lumiflow_harness)
endfunction()

add_subdirectory(solvers/core)
add_subdirectory(solvers/view)
add_subdirectory(harness/fields)
add_subdirectory(harness)
add_subdirectory(solvers/render)
add_subdirectory(solvers/euler)
add_subdirectory(solvers/sph)
add_subdirectory(app)

if(LUMIFLOW_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(LUMIFLOW_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
