# Fuzzing of the loaders (specs, render scenes, .scn, OBJ, euler and SPH scene files).
#   lumiflow_fuzz                    the deterministic mutation driver (fuzz_driver.cpp)
#   lumiflow_fuzz_regression_tests   replays tests/fuzz/regressions/** (GTest, label unit)
#   ctest: fuzz.smoke (label unit, ~200 mutants), fuzz.full (label slow, fixed budget)
# See README.md in this folder.
add_library(lumiflow_fuzz_support STATIC fuzz_support.cpp)
target_link_libraries(lumiflow_fuzz_support PUBLIC lumiflow_solvers)
# Bind every symbol at start-up: each forked child would otherwise resolve them again.
target_link_options(lumiflow_fuzz_support INTERFACE -Wl,-z,now)

add_executable(lumiflow_fuzz fuzz_driver.cpp)
target_link_libraries(lumiflow_fuzz PRIVATE lumiflow_fuzz_support)
target_compile_definitions(lumiflow_fuzz PRIVATE LUMIFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                 LUMIFLOW_FUZZ_DEFAULT_FINDINGS="${CMAKE_CURRENT_BINARY_DIR}/findings")

# Smoke: 29 mutants per target (7 targets, ~200 in all), every ctest run.
add_test(NAME fuzz.smoke COMMAND lumiflow_fuzz --mutants 29 --seed 1)
set_tests_properties(fuzz.smoke PROPERTIES LABELS "unit" TIMEOUT 300)
# Full: a fixed budget of 500 mutants per target (3,500 in all), sized for ~60-90 s in Release
# on 2 cores (plus the watchdog's 4 s per hang while hangs remain). LUMIFLOW_FUZZ_MUTANTS (per
# target) overrides it for longer local runs; LUMIFLOW_FUZZ_SEED changes the seed. Its mutants
# (indices from 1,000,000) are not the smoke test's.
add_test(NAME fuzz.full COMMAND lumiflow_fuzz --default-mutants 500 --first 1000000)
set_tests_properties(fuzz.full PROPERTIES LABELS "slow" TIMEOUT 900)

# Saved reproducers, one test per file; discovered when ctest runs, so a new file needs no rebuild.
add_executable(lumiflow_fuzz_regression_tests regression_test.cpp)
target_link_libraries(lumiflow_fuzz_regression_tests PRIVATE lumiflow_fuzz_support GTest::gtest GTest::gtest_main)
target_compile_definitions(lumiflow_fuzz_regression_tests PRIVATE LUMIFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(lumiflow_fuzz_regression_tests PROPERTIES LABELS "unit" DISCOVERY_TIMEOUT 60
                     DISCOVERY_MODE PRE_TEST)

# Optional: libFuzzer executables, one per target (configure the project with clang).
option(LUMIFLOW_LIBFUZZER "Build libFuzzer entry points for the loaders (needs clang)" OFF)
if(LUMIFLOW_LIBFUZZER)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(WARNING "LUMIFLOW_LIBFUZZER needs clang (CMAKE_CXX_COMPILER=clang++); libFuzzer targets skipped")
  else()
    foreach(target spec render_scene scn obj euler_scene sph_scene render_spec_scene)
      add_executable(lumiflow_libfuzzer_${target} libfuzzer_entry.cpp)
      target_link_libraries(lumiflow_libfuzzer_${target} PRIVATE lumiflow_fuzz_support)
      target_compile_definitions(lumiflow_libfuzzer_${target} PRIVATE LUMIFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                                       LUMIFLOW_FUZZ_TARGET="${target}")
      target_compile_options(lumiflow_libfuzzer_${target} PRIVATE -fsanitize=fuzzer)
      target_link_options(lumiflow_libfuzzer_${target} PRIVATE -fsanitize=fuzzer)
    endforeach()
  endif()
endif()
