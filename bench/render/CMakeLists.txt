lumiflow_add_benchmark(lumiflow-bench-render render_bench.cpp)
target_compile_definitions(lumiflow-bench-render PRIVATE LUMIFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
