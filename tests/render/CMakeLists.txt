lumiflow_add_test_suite(lumiflow_render_fresnel_tests physics fresnel_test.cpp)
lumiflow_add_test_suite(lumiflow_render_unit_tests unit optics_test.cpp geometry_test.cpp scene_test.cpp scene_schema_test.cpp camera_test.cpp
                          scene_robustness_test.cpp whitted_robustness_test.cpp)
lumiflow_add_test_suite(lumiflow_render_physics_tests physics integrator_test.cpp)
