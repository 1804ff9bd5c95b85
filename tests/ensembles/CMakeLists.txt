edwards_test(test_auxiliary_field test_auxiliary_field.cpp LIBS edwards::ensembles)
edwards_test(test_auxiliary_langevin test_auxiliary_langevin.cpp LIBS edwards::ensembles)
edwards_test(test_auxiliary_sampling test_auxiliary_sampling.cpp LIBS edwards::ensembles)
edwards_test(test_blocked_state test_blocked_state.cpp LIBS edwards::ensembles)
