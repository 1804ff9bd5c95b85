edwards_test(test_statistics test_statistics.cpp LIBS edwards::analysis)
edwards_test(test_schedule test_schedule.cpp LIBS edwards::analysis)
edwards_test(test_trigger test_trigger.cpp LIBS edwards::analysis)
edwards_test(test_annealing_scheduler test_annealing_scheduler.cpp LIBS edwards::analysis)
