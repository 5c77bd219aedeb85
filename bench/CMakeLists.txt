# Benchmark programs (not part of the test suite; see bench/run_bench.sh and doc/benchmarks.md).
add_executable(bench_lattice bench_lattice.cpp)
target_link_libraries(bench_lattice PRIVATE pmfrag::pm pmfrag_options)
