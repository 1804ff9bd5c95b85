# LAMMPS (Debian's `lmp`) as an oracle for forces and trajectories; skipped with a message when
# lmp is missing. Labels: oracle, integration.
edwards_test(test_lammps_oracle test_lammps_oracle.cpp LIBS edwards::dynamics edwards::io fmt::fmt TIMEOUT 300)
set_tests_properties(test_lammps_oracle PROPERTIES LABELS "oracle;integration")
target_include_directories(test_lammps_oracle PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(test_lammps_oracle PRIVATE ORACLE_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  ORACLE_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/oracle-runs")
