# pm: the particle-model engine. No deal.II here.
add_library(pm
  bond_forces.cpp
  contacts.cpp
  fracture.cpp
  lattice.cpp
  model_builder.cpp
  output/hdf5_support.cpp
  output/run_reader.cpp
  output/run_writer.cpp
  output/xdmf.cpp
  shapes.cpp
  simulation.cpp
  stable_time_step.cpp
  time_function.cpp
)
add_library(pmfrag::pm ALIAS pm)
target_include_directories(pm PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pm PUBLIC OpenMP::OpenMP_CXX Boost::boost PRIVATE pmfrag_options hdf5::hdf5)
# The version stamped into run files (/meta/pmfrag_version).
target_compile_definitions(pm PRIVATE PMFRAG_VERSION="${PROJECT_VERSION}")
