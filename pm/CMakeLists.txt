# pm: the particle-model engine. No deal.II here.
add_library(pm
  bond_forces.cpp
  build_info.cpp
  case/case_file.cpp
  case/shape_reader.cpp
  case/toml_reader.cpp
  contacts.cpp
  fracture.cpp
  lattice.cpp
  model_builder.cpp
  output/hdf5_support.cpp
  output/run_reader.cpp
  output/run_writer.cpp
  output/xdmf.cpp
  run/probes.cpp
  run/progress.cpp
  run/runner.cpp
  shapes.cpp
  simulation.cpp
  stable_time_step.cpp
  time_function.cpp
)
add_library(pmfrag::pm ALIAS pm)
target_include_directories(pm PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pm PUBLIC OpenMP::OpenMP_CXX Boost::boost PkgConfig::TOMLPP
                      PRIVATE pmfrag_options hdf5::hdf5)

# Provenance written into every run file.
execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE PMFRAG_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT PMFRAG_GIT_REVISION)
  set(PMFRAG_GIT_REVISION "unknown")
endif()
string(TOUPPER "${CMAKE_BUILD_TYPE}" _pm_bt)
set_source_files_properties(build_info.cpp PROPERTIES COMPILE_DEFINITIONS
  "PMFRAG_GIT_REVISION=\"${PMFRAG_GIT_REVISION}\";PMFRAG_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\";PMFRAG_CXX_FLAGS=\"${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_pm_bt}} -O3 -march=native(if PMFRAG_NATIVE=${PMFRAG_NATIVE})\"")
