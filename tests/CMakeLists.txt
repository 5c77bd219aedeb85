pmfrag_add_test(test_pm_core
  SOURCES pm/test_force_law.cpp pm/test_lattice.cpp pm/test_dynamics.cpp pm/test_bond_forces.cpp
          pm/test_fracture_bc.cpp pm/test_contacts.cpp
  LIBS pmfrag::pm)
pmfrag_add_test(test_case_file SOURCES pm/test_case_file.cpp LIBS pmfrag::pm)
pmfrag_add_test(test_golden SOURCES pm/test_golden.cpp LIBS pmfrag::pm)
pmfrag_add_test(test_shapes SOURCES pm/test_shapes.cpp LIBS pmfrag::pm)
# Links HDF5 directly only to craft malformed files for the reader tests.
pmfrag_add_test(test_output SOURCES pm/test_output.cpp LIBS pmfrag::pm hdf5::hdf5 PREFIX "output.")
pmfrag_add_test(test_cli SOURCES pm/test_cli.cpp LIBS pmfrag::pm)
target_compile_definitions(test_cli PRIVATE PMFRAG_EXE="$<TARGET_FILE:pmfrag>")
add_dependencies(test_cli pmfrag)
pmfrag_add_test(test_bridge
  SOURCES bridge/test_lattice_bonds.cpp bridge/test_bond_properties.cpp bridge/test_cauchy_born.cpp
          bridge/test_wave_speeds.cpp bridge/test_strength.cpp bridge/test_fracture_energy.cpp
          bridge/test_stable_step.cpp bridge/test_calibration.cpp bridge/test_mixture.cpp
          bridge/test_finite_specimen.cpp bridge/test_cli.cpp bridge/test_case_targets.cpp
  LIBS pmfrag::bridge)
target_compile_options(test_bridge PRIVATE ${PMFRAG_EIGEN_AVX512_WORKAROUND})
pmfrag_add_test(test_bridge_dynamics
  SOURCES bridge/test_wave_pulse.cpp
  LIBS pmfrag::bridge)
target_compile_options(test_bridge_dynamics PRIVATE ${PMFRAG_EIGEN_AVX512_WORKAROUND})

# Every C++ file follows the committed .clang-format.
find_program(CLANG_FORMAT clang-format)
if(CLANG_FORMAT)
  file(GLOB_RECURSE PMFRAG_FORMATTED_SOURCES CONFIGURE_DEPENDS
    ${PROJECT_SOURCE_DIR}/pm/*.cpp ${PROJECT_SOURCE_DIR}/pm/*.hpp
    ${PROJECT_SOURCE_DIR}/bridge/*.cpp ${PROJECT_SOURCE_DIR}/bridge/*.hpp
    ${PROJECT_SOURCE_DIR}/apps/*.cpp ${PROJECT_SOURCE_DIR}/bench/*.cpp
    ${PROJECT_SOURCE_DIR}/tests/*.cpp ${PROJECT_SOURCE_DIR}/tests/*.hpp)
  add_test(NAME format.clang_format
           COMMAND ${CLANG_FORMAT} --dry-run --Werror ${PMFRAG_FORMATTED_SOURCES})
endif()
# fem_reference (deal.II): analytic static and dynamic tests, output, the `fem` command.
pmfrag_add_test(test_fem SOURCES fem/test_fem_static.cpp fem/test_fem_dynamic.cpp
  LIBS pmfrag::fem PREFIX "fem.")
pmfrag_add_test(test_fem_cli SOURCES fem/test_fem_cli.cpp LIBS pmfrag::fem_case PREFIX "fem.")
