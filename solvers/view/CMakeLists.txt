# lumiflow_view: what the families share to look at their results: rays and boxes, NRenderer's
# pinhole camera and its JSON object, the box outline, the emission-absorption volume renderer
# (generic over the grid) and the particle splatter. Depends on core only.
add_library(lumiflow_view
  camera_json.cpp
  particle_render.cpp
  volume_render.cpp)
target_link_libraries(lumiflow_view PUBLIC lumiflow_core)
