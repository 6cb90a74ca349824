lumiflow_add_benchmark(lumiflow-bench-render render_bench.cpp)
target_compile_definitions(lumiflow-bench-render PRIVATE LUMIFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The live anchor (BM_PrimaryRaysEmbreeAnchor): the same rays traced by Embree 3, built only
# where Debian's libembree-dev is installed (scripts/install-deps.sh --anchors).
find_package(embree 3 QUIET)
if(embree_FOUND)
  target_sources(lumiflow-bench-render PRIVATE embree_anchor.cpp)
  target_link_libraries(lumiflow-bench-render PRIVATE embree)
  message(STATUS "Embree ${embree_VERSION} found: lumiflow-bench-render includes the Embree anchor")
endif()
