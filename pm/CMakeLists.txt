# pm: the particle-model engine, in layers that only depend downwards (a link error if broken):
#   pm_core    lattices, shapes, builder, kernels, Simulation, dt choice; no TOML, HDF5 or process
#   pm_case    case files (TOML) -> ModelSpec + run settings          (pm_core + toml++)
#   pm_output  HDF5 run files, XDMF, CSV                              (pm_core + HDF5)
#   pm_run     run plan, scheduled output, runner, probes, progress  (pm_case + pm_output)
# pmfrag::pm is all of them, for programs and tests. No deal.II anywhere here.
add_library(pm_core
  bond_forces.cpp
  build_info.cpp
  contact_pair_list.cpp
  contacts.cpp
  fracture.cpp
  fragments.cpp
  heterogeneity.cpp
  lattice.cpp
  model_builder.cpp
  network_lattice.cpp
  random_network.cpp
  random_network_2d.cpp
  random_network_3d.cpp
  regular_file.cpp
  shapes.cpp
  simulation.cpp
  stable_time_step.cpp
  time_function.cpp
  time_step.cpp
)
target_include_directories(pm_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pm_core PUBLIC OpenMP::OpenMP_CXX Boost::boost
                              PRIVATE pmfrag_options CGAL::CGAL voro::voro)
# CGAL's filtered predicates switch the FPU rounding mode; without -frounding-math GCC may fold
# interval arithmetic across those switches (CGAL's own advice).
set_source_files_properties(random_network_2d.cpp random_network_3d.cpp PROPERTIES
                            COMPILE_OPTIONS -frounding-math)

add_library(pm_case case/case_file.cpp case/shape_reader.cpp case/toml_reader.cpp)
target_link_libraries(pm_case PUBLIC pm_core PkgConfig::TOMLPP PRIVATE pmfrag_options)

add_library(pm_output
  output/checkpoint_file.cpp output/hdf5_support.cpp output/run_reader.cpp output/run_writer.cpp
  output/xdmf.cpp)
target_link_libraries(pm_output PUBLIC pm_core PRIVATE pmfrag_options hdf5::hdf5)

add_library(pm_run run/probes.cpp run/progress.cpp run/run_fragments.cpp run/run_plan.cpp
                   run/runner.cpp run/scheduled_output.cpp run/stop_request.cpp
                   run/thread_tuner.cpp run/threads.cpp)
target_link_libraries(pm_run PUBLIC pm_case pm_output PRIVATE pmfrag_options)

add_library(pm INTERFACE)
target_link_libraries(pm INTERFACE pm_run)
add_library(pmfrag::pm ALIAS pm)
add_library(pmfrag::pm_core ALIAS pm_core)
add_library(pmfrag::pm_case ALIAS pm_case)

# Provenance written into every run file: the revision and the real compile flags of pm_core
# (the kernels' flags), read back from the target so they cannot drift from the build.
execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE PMFRAG_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT PMFRAG_GIT_REVISION)
  set(PMFRAG_GIT_REVISION "unknown")
endif()
string(TOUPPER "${CMAKE_BUILD_TYPE}" _pm_bt)
set(_pm_flags "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_pm_bt}}")
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  string(APPEND _pm_flags " -O3 -fno-math-errno")
  if(PMFRAG_NATIVE)
    string(APPEND _pm_flags " -march=native")
  endif()
endif()
string(STRIP "${_pm_flags}" _pm_flags)
string(REGEX REPLACE " +" " " _pm_flags "${_pm_flags}")
set_source_files_properties(build_info.cpp PROPERTIES COMPILE_DEFINITIONS
  "PMFRAG_GIT_REVISION=\"${PMFRAG_GIT_REVISION}\";PMFRAG_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\";PMFRAG_CXX_FLAGS=\"${_pm_flags}\";PMFRAG_COMPILER=\"${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}\"")
