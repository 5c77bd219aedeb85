pmfrag_add_test(test_pm_core
  SOURCES pm/test_force_law.cpp pm/test_lattice.cpp pm/test_dynamics.cpp pm/test_fracture_bc.cpp pm/test_contacts.cpp
  LIBS pmfrag::pm)
pmfrag_add_test(test_case_file SOURCES pm/test_case_file.cpp LIBS pmfrag::pm)
pmfrag_add_test(test_golden SOURCES pm/test_golden.cpp LIBS pmfrag::pm)
pmfrag_add_test(test_shapes SOURCES pm/test_shapes.cpp LIBS pmfrag::pm)
