# GoogleTest suites, one executable per folder, discovered by ctest with labels:
#   unit     fast checks of one piece          physics  analytic oracles of an algorithm
#   golden   quick-scale runs against golden/  slow     anything over ~20 s
function(lumiflow_add_test_suite name label)
  foreach(src IN LISTS ARGN)
    if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${src})
      message(WARNING "test suite ${name}: ${src} does not exist; suite skipped")
      return()
    endif()
  endforeach()
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE lumiflow_solvers GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE LUMIFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             LUMIFLOW_BINARY="$<TARGET_FILE:lumiflow>")
  gtest_discover_tests(${name} PROPERTIES LABELS "${label}" DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(core)
add_subdirectory(harness)
foreach(family render euler sph)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${family}/CMakeLists.txt)
    add_subdirectory(${family})
  endif()
endforeach()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/CMakeLists.txt)
  add_subdirectory(fuzz)
endif()
add_subdirectory(golden)
add_subdirectory(report)

# The benchmark tooling (scripts/bench*.py, report/speed.py), on synthetic Google Benchmark JSON.
foreach(t bench_counters bench_history bench_stats bench_ab speed_page)
  add_test(NAME scripts.${t} COMMAND ${LUMIFLOW_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/${t}_test.py)
  set_tests_properties(scripts.${t} PROPERTIES LABELS "unit")
endforeach()
