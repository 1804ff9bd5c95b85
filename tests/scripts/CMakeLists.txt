# The analysis scripts against data whose answer is known (label integration: a Python test has no
# build target, which the sanitizer phase of scripts/test.sh builds for every unit-labelled test): stress_response.py on
# synthetic exchange outputs, Gaussian tau whose exponential tilt by h is exact (h5py, numpy).
find_program(EDWARDS_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT EDWARDS_PYTHON3)
  add_test(NAME test_stress_response COMMAND ${CMAKE_COMMAND} -E echo "python3 missing: test_stress_response skipped")
  set_tests_properties(test_stress_response PROPERTIES LABELS integration SKIP_REGULAR_EXPRESSION "skipped")
  return()
endif()
add_test(NAME test_stress_response COMMAND ${EDWARDS_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_stress_response.py
  ${PROJECT_SOURCE_DIR}/scripts/stress_response.py ${CMAKE_CURRENT_BINARY_DIR}/scratch)
set_tests_properties(test_stress_response PROPERTIES LABELS integration TIMEOUT 60 SKIP_RETURN_CODE 77)
