# The viewing pieces the families share: the camera and its JSON object. (The volume renderer
# and the particle splatter are tested with the grids and particles they draw, in tests/euler
# and tests/sph.)
lumiflow_add_test_suite(lumiflow_view_tests unit camera_test.cpp LINKS lumiflow_view)
