# SPH benchmarks: neighbour search (27k, 104k particles), WCSPH steps per phase, DFSPH and IISPH steps.
lumiflow_add_benchmark(lumiflow-bench-sph sph_bench.cpp)
