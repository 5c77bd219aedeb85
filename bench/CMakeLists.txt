# Benchmark programs (not part of the test suite; see bench/run_bench.sh and doc/benchmarks.md).
add_executable(bench_lattice bench_lattice.cpp)
target_link_libraries(bench_lattice PRIVATE pmfrag::pm pmfrag_options)
# fem_reference speed: static 2-D / 3-D (set-up, assembly, AMG, CG) and the explicit loop.
if(PMFRAG_BUILD_FEM)
  add_executable(bench_fem bench_fem.cpp)
  target_link_libraries(bench_fem PRIVATE pmfrag::fem pmfrag_options)
endif()
