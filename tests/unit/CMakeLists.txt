edwards_test(test_contact_law test_contact_law.cpp LIBS edwards::dynamics)
edwards_test(test_lees_edwards test_lees_edwards.cpp LIBS edwards::geometry)
