lumiflow_add_test_suite(lumiflow_harness_tests unit artifact_test.cpp repeat_test.cpp spec_test.cpp hostile_spec_test.cpp free_cores_test.cpp run_store_test.cpp golden_test.cpp cli_test.cpp sha256_test.cpp atomic_file_test.cpp
  USES_CLI LINKS lumiflow_harness)
