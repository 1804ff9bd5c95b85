# The README's main job, end to end: `edwards reproduce --quick` through the real binary, then
# the report checked against the stage files it was made from (check_report.py).
add_test(NAME test_reproduce_quick
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_reproduce.sh $<TARGET_FILE:edwards> ${CMAKE_CURRENT_BINARY_DIR}/quick
          ${PROJECT_SOURCE_DIR})
set_tests_properties(test_reproduce_quick PROPERTIES LABELS integration TIMEOUT 600)
