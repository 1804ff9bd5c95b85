edwards_test(test_auxiliary_field test_auxiliary_field.cpp LIBS edwards::ensembles)
