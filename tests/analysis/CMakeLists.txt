edwards_test(test_statistics test_statistics.cpp LIBS edwards::analysis)
