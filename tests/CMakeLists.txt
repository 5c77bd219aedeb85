pmfrag_add_test(test_pm_core
  SOURCES pm/test_force_law.cpp pm/test_lattice.cpp pm/test_dynamics.cpp pm/test_bond_forces.cpp
  LIBS pmfrag::pm)
