edwards_test(test_msd_response test_msd_response.cpp LIBS edwards::observables)
edwards_test(test_perturbation_force test_perturbation_force.cpp LIBS edwards::observables)
