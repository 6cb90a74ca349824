lumiflow_add_test_suite(lumiflow_render_fresnel_tests physics fresnel_test.cpp LINKS lumiflow_render)
lumiflow_add_test_suite(lumiflow_render_unit_tests unit optics_test.cpp geometry_test.cpp scene_test.cpp
                          scene_lights_test.cpp
                          LINKS lumiflow_render)
# The scene schema and the drivers' reading of scenes (validation, mesh inputs, warnings).
lumiflow_add_test_suite(lumiflow_render_driver_tests unit scene_schema_test.cpp scene_robustness_test.cpp
                          LINKS lumiflow_render_drivers)
lumiflow_add_test_suite(lumiflow_render_physics_tests physics integrator_test.cpp whitted_robustness_test.cpp
                          environment_test.cpp LINKS lumiflow_render)
# Packets of rays against single rays: every hit the same, over the shipped scenes and random ones.
lumiflow_add_test_suite(lumiflow_render_packet_tests unit packet_test.cpp LINKS lumiflow_render)
