# GoogleTest suites, one executable per folder, discovered by ctest with labels:
#   unit     fast checks of one piece          physics  analytic oracles of an algorithm
#   golden   quick-scale runs against golden/  slow     anything over ~20 s
# Each suite links only the libraries it tests (LINKS), so a test of a family cannot lean on
# the harness unless it says so; USES_CLI marks a suite that runs the lumiflow program. A
# source that does not exist is an error: a renamed file must not silently drop its suite.
set(LUMIFLOW_TESTS_DIR ${CMAKE_CURRENT_SOURCE_DIR})
function(lumiflow_add_test_suite name label)
  cmake_parse_arguments(PARSE_ARGV 2 suite "USES_CLI" "" "LINKS")
  foreach(src IN LISTS suite_UNPARSED_ARGUMENTS)
    if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${src})
      message(FATAL_ERROR "test suite ${name}: ${CMAKE_CURRENT_SOURCE_DIR}/${src} does not exist")
    endif()
  endforeach()
  if(NOT suite_LINKS)
    message(FATAL_ERROR "test suite ${name}: say which libraries it tests (LINKS ...)")
  endif()
  add_executable(${name} ${suite_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${suite_LINKS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${LUMIFLOW_TESTS_DIR})  # support/
  target_compile_definitions(${name} PRIVATE LUMIFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(suite_USES_CLI)  # the suite runs the lumiflow program (LUMIFLOW_BINARY)
    target_compile_definitions(${name} PRIVATE LUMIFLOW_BINARY="$<TARGET_FILE:lumiflow>")
    add_dependencies(${name} lumiflow)
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS "${label}" DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(core)
add_subdirectory(harness)
foreach(layer view render euler sph)
  add_subdirectory(${layer})
endforeach()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/CMakeLists.txt)
  add_subdirectory(fuzz)
endif()
# The layers of the top-level CMakeLists.txt: no library includes a layer above it.
add_test(NAME layering COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_layers.cmake)
set_tests_properties(layering PROPERTIES LABELS "unit")
# docs/parameters.md is what the solvers' documentation tables say today.
add_test(NAME param_docs COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DLUMIFLOW=$<TARGET_FILE:lumiflow>
                                 -P ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_param_docs.cmake)
set_tests_properties(param_docs PROPERTIES LABELS "unit")
add_subdirectory(golden)
add_subdirectory(report)

# The benchmark tooling (scripts/bench*.py, report/speed.py), on synthetic Google Benchmark JSON.
foreach(t bench_counters bench_history bench_stats bench_ab speed_page)
  add_test(NAME scripts.${t} COMMAND ${LUMIFLOW_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/${t}_test.py)
  set_tests_properties(scripts.${t} PROPERTIES LABELS "unit")
endforeach()
