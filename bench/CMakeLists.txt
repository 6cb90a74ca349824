# Google Benchmark programs (build/bin/lumiflow-bench-*), all built by the target
# lumiflow-benchmarks. Run them with scripts/bench.sh (history: bench/history/), compare runs
# with scripts/bench-compare.sh and two revisions with scripts/bench-ab.sh.
add_custom_target(lumiflow-benchmarks)
function(lumiflow_add_benchmark name)
  foreach(src IN LISTS ARGN)
    if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${src})
      message(FATAL_ERROR "benchmark ${name}: ${CMAKE_CURRENT_SOURCE_DIR}/${src} does not exist")
    endif()
  endforeach()
  # bench_main.cpp: Google Benchmark's main plus the build's provenance in the JSON context.
  add_executable(${name} ${ARGN} ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/bench_main.cpp)
  target_link_libraries(${name} PRIVATE lumiflow_solvers benchmark::benchmark)
  add_dependencies(lumiflow-benchmarks ${name})
endfunction()

lumiflow_add_benchmark(lumiflow-bench-core core_bench.cpp)
foreach(family render euler sph)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${family}/CMakeLists.txt)
    add_subdirectory(${family})
  endif()
endforeach()
