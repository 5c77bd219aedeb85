pmfrag_add_test(test_pm_core
  SOURCES pm/test_force_law.cpp pm/test_lattice.cpp pm/test_dynamics.cpp
  LIBS pmfrag::pm)
# Links HDF5 directly only to craft malformed files for the reader tests.
pmfrag_add_test(test_output SOURCES pm/test_output.cpp LIBS pmfrag::pm hdf5::hdf5 PREFIX "output.")
