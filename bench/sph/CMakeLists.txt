# SPH benchmarks: neighbour search (27k, 104k particles) and WCSPH steps per phase.
lumiflow_add_benchmark(lumiflow-bench-sph sph_bench.cpp)
