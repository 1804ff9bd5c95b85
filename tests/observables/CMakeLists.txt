edwards_test(test_msd_response test_msd_response.cpp LIBS edwards::observables)
edwards_test(test_perturbation_force test_perturbation_force.cpp LIBS edwards::observables)
edwards_test(test_kinetic_temperature test_kinetic_temperature.cpp LIBS edwards::observables)
edwards_test(test_pressure_energy test_pressure_energy.cpp LIBS edwards::observables)
