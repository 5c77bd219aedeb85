pmfrag_add_test(test_pm_core
  SOURCES pm/test_force_law.cpp pm/test_lattice.cpp pm/test_dynamics.cpp pm/test_fracture_bc.cpp pm/test_contacts.cpp
  LIBS pmfrag::pm)
pmfrag_add_test(test_case_file SOURCES pm/test_case_file.cpp LIBS pmfrag::pm)
pmfrag_add_test(test_golden SOURCES pm/test_golden.cpp LIBS pmfrag::pm)
pmfrag_add_test(test_shapes SOURCES pm/test_shapes.cpp LIBS pmfrag::pm)
# Links HDF5 directly only to craft malformed files for the reader tests.
pmfrag_add_test(test_output SOURCES pm/test_output.cpp LIBS pmfrag::pm hdf5::hdf5 PREFIX "output.")
pmfrag_add_test(test_cli SOURCES pm/test_cli.cpp LIBS pmfrag::pm)
target_compile_definitions(test_cli PRIVATE PMFRAG_EXE="$<TARGET_FILE:pmfrag>")
add_dependencies(test_cli pmfrag)
