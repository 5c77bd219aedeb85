pmfrag_add_test(test_pm_core
  SOURCES pm/test_force_law.cpp pm/test_lattice.cpp pm/test_dynamics.cpp
  LIBS pmfrag::pm)
pmfrag_add_test(test_shapes SOURCES pm/test_shapes.cpp LIBS pmfrag::pm)
