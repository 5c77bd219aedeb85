# Benchmark programs (not part of the test suite; see bench/run_bench.sh and doc/benchmarks.md).
add_executable(bench_lattice bench_lattice.cpp)
target_link_libraries(bench_lattice PRIVATE pmfrag::pm pmfrag_options)
# The paper's fracturing runs: rates, the run's overhead, the step's shares (doc/benchmarks.md).
add_executable(bench_cases bench_cases.cpp)
target_link_libraries(bench_cases PRIVATE pmfrag::open pmfrag_options)
target_compile_definitions(bench_cases PRIVATE PMFRAG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# fem_reference speed: static 2-D / 3-D (set-up, assembly, AMG, CG) and the explicit loop.
if(PMFRAG_BUILD_FEM)
  add_executable(bench_fem bench_fem.cpp)
  target_link_libraries(bench_fem PRIVATE pmfrag::fem pmfrag_options)
endif()
# Contact friction's cost: the same mid-run state stepped with and without friction.
add_executable(bench_friction bench_friction.cpp)
target_link_libraries(bench_friction PRIVATE pmfrag::open pmfrag_options)
target_compile_definitions(bench_friction PRIVATE PMFRAG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Random networks' geometry: sites, Delaunay, clipped Voronoi cells at 1e5 / 1e6 sites.
add_executable(bench_random_network bench_random_network.cpp)
target_link_libraries(bench_random_network PRIVATE pmfrag::pm_core pmfrag_options)
# The bond kernel on random networks against the regular lattices (rate per bond, issue 16).
add_executable(bench_network_kernel bench_network_kernel.cpp)
target_link_libraries(bench_network_kernel PRIVATE pmfrag::pm pmfrag_options)
