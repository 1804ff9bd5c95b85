# LAMMPS both ways through the real programs: edwards pack -> lmp (run, write_data) -> edwards
# shear. Skipped (exit 77) with a message when lmp is not installed. Labels: oracle, integration.
add_test(NAME test_lammps_roundtrip
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/roundtrip.sh $<TARGET_FILE:edwards> ${CMAKE_CURRENT_BINARY_DIR}/run
          ${PROJECT_SOURCE_DIR})
set_tests_properties(test_lammps_roundtrip PROPERTIES LABELS "oracle;integration" TIMEOUT 300 SKIP_RETURN_CODE 77)
