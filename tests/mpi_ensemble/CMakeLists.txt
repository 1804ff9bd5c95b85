# Ensembles over MPI ranks (label mpi, integration): `edwards fdt --trajectories 3` on one process
# and under mpirun -np 1 and -np 2, stops and restarts across rank counts, the same numbers bit
# for bit (compare_ranks.py, h5py; ~20 s). Built only with the MPI rank group (modules/mpi) and
# an mpirun; otherwise a placeholder says it skipped.
find_program(EDWARDS_MPIEXEC NAMES mpirun mpiexec)
find_program(EDWARDS_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT TARGET edwards::mpi OR NOT EDWARDS_MPIEXEC OR NOT EDWARDS_PYTHON3)
  add_test(NAME test_mpi_ensemble COMMAND ${CMAKE_COMMAND} -E echo
    "MPI rank group not built or mpirun / python3 missing: test_mpi_ensemble skipped")
  set_tests_properties(test_mpi_ensemble PROPERTIES LABELS "mpi;integration" SKIP_REGULAR_EXPRESSION "skipped")
  return()
endif()
add_test(NAME test_mpi_ensemble COMMAND ${EDWARDS_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/compare_ranks.py
  $<TARGET_FILE:edwards> ${EDWARDS_MPIEXEC} ${CMAKE_CURRENT_BINARY_DIR}/scratch)
set_tests_properties(test_mpi_ensemble PROPERTIES LABELS "mpi;integration" TIMEOUT 120)
