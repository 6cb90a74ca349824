# lumiflow_harness: experiment specs, sweeps, case ids, the run store, goldens, progress
# and provenance. The JSON schemas of experiments/schema are embedded into the library.
file(GLOB LUMIFLOW_SCHEMAS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/experiments/schema/*.json)
lumiflow_embed_text(${CMAKE_BINARY_DIR}/generated/embedded_schemas.cpp lumiflow::harness embedded_schema
  ${LUMIFLOW_SCHEMAS})

add_library(lumiflow_harness
  artifact.cpp
  atomic_file.cpp
  cost_estimate.cpp
  free_cores.cpp
  golden.cpp
  parallel_runner.cpp
  plan_format.cpp
  progress.cpp
  provenance.cpp
  repeat.cpp
  run_store.cpp
  runner.cpp
  sha256.cpp
  solver.cpp
  spec.cpp
  store_lock.cpp
  video/animation_writer.cpp
  video/video_encoder.cpp
  ${CMAKE_BINARY_DIR}/generated/embedded_schemas.cpp
  ${LUMIFLOW_BUILD_INFO_CPP})
add_dependencies(lumiflow_harness lumiflow_build_info)
target_include_directories(lumiflow_harness PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(lumiflow_harness SYSTEM PRIVATE ${VALIJSON_INCLUDE_DIR})
target_link_libraries(lumiflow_harness PUBLIC lumiflow_core lumiflow_fields CLI11::CLI11)
