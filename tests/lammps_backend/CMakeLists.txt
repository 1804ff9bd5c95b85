# The LAMMPS backend against the native engine (labels oracle, integration). Built only when the
# backend is (modules/lammps: liblammps-dev found); otherwise a placeholder test says it skipped.
if(NOT TARGET edwards::lammps)
  add_test(NAME test_lammps_backend COMMAND ${CMAKE_COMMAND} -E echo
    "LAMMPS backend not built (liblammps-dev not found): test_lammps_backend skipped")
  set_tests_properties(test_lammps_backend PROPERTIES LABELS "oracle;integration" SKIP_REGULAR_EXPRESSION "skipped")
  return()
endif()
edwards_test(test_lammps_backend test_lammps_backend.cpp
  LIBS edwards::lammps edwards::analysis edwards::observables edwards::io fmt::fmt TIMEOUT 300)
set_tests_properties(test_lammps_backend PROPERTIES LABELS "oracle;integration")
target_compile_definitions(test_lammps_backend PRIVATE ORACLE_DATA_DIR="${CMAKE_SOURCE_DIR}/tests/oracle/data")
