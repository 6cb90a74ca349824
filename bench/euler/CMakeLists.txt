lumiflow_add_benchmark(lumiflow-bench-euler euler_bench.cpp)
