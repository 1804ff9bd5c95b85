edwards_test(test_contact_law test_contact_law.cpp LIBS edwards::dynamics)
edwards_test(test_lees_edwards test_lees_edwards.cpp LIBS edwards::geometry)
edwards_test(test_pair_images test_pair_images.cpp LIBS edwards::forces)
edwards_test(test_spatial_order test_spatial_order.cpp LIBS edwards::forces)
edwards_test(test_parallel test_parallel.cpp LIBS edwards::core)
edwards_test(test_ranks test_ranks.cpp LIBS edwards::core)
edwards_test(test_rng test_rng.cpp LIBS edwards::core)
# The order run_all starts its child processes in (the program's own header).
edwards_test(test_child_schedule test_child_schedule.cpp LIBS edwards::core)
target_include_directories(test_child_schedule PRIVATE ${CMAKE_SOURCE_DIR}/apps/edwards)
# The forces of reproduce's pooled packings (the program's own plan).
edwards_test(test_reproduce_plan test_reproduce_plan.cpp)
target_sources(test_reproduce_plan PRIVATE ${CMAKE_SOURCE_DIR}/apps/edwards/reproduce_plan.cpp)
target_include_directories(test_reproduce_plan PRIVATE ${CMAKE_SOURCE_DIR}/apps/edwards)
