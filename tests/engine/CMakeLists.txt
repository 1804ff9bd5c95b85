edwards_test(test_newton test_newton.cpp LIBS edwards::protocols)
edwards_test(test_energy_conservation test_energy_conservation.cpp LIBS edwards::protocols LABEL integration)
edwards_test(test_neighbor_list test_neighbor_list.cpp LIBS edwards::protocols LABEL integration)
edwards_test(test_packing test_packing.cpp LIBS edwards::protocols LABEL integration)
