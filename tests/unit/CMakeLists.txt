edwards_test(test_contact_law test_contact_law.cpp LIBS edwards::dynamics)
edwards_test(test_lees_edwards test_lees_edwards.cpp LIBS edwards::geometry)
edwards_test(test_pair_images test_pair_images.cpp LIBS edwards::forces)
edwards_test(test_spatial_order test_spatial_order.cpp LIBS edwards::forces)
