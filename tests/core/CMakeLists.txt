lumiflow_add_test_suite(lumiflow_core_tests unit rng_test.cpp param_reader_test.cpp param_docs_test.cpp image_test.cpp parallel_test.cpp hostile_input_test.cpp json_overrides_test.cpp thread_pool_test.cpp
  LINKS lumiflow_core)
