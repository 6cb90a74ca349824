# Google Benchmark programs (build/bin/lumiflow-bench-*). Run them with scripts/bench.sh;
# compare with a stored baseline with scripts/bench-compare.sh.
function(lumiflow_add_benchmark name)
  foreach(src IN LISTS ARGN)
    if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${src})
      message(WARNING "benchmark ${name}: ${src} does not exist; skipped")
      return()
    endif()
  endforeach()
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE lumiflow_solvers benchmark::benchmark benchmark::benchmark_main)
endfunction()

lumiflow_add_benchmark(lumiflow-bench-core core_bench.cpp)
foreach(family render euler sph)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${family}/CMakeLists.txt)
    add_subdirectory(${family})
  endif()
endforeach()
