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
# run_fdt through the LAMMPS engine against the native engine (`edwards fdt --backend lammps`; the
# engine adapter is the program's own header, apps/edwards/fdt_lammps_engine.hpp).
edwards_test(test_lammps_fdt test_lammps_fdt.cpp
  LIBS edwards::lammps edwards::protocols edwards::analysis edwards::observables edwards::io fmt::fmt TIMEOUT 300)
set_tests_properties(test_lammps_fdt PROPERTIES LABELS "oracle;integration")
target_compile_definitions(test_lammps_fdt PRIVATE ORACLE_DATA_DIR="${CMAKE_SOURCE_DIR}/tests/oracle/data")
target_include_directories(test_lammps_fdt PRIVATE ${CMAKE_SOURCE_DIR}/apps/edwards)
# The restart checks compare every dataset of two result files (tests/reliability's helper, HDF5).
target_include_directories(test_lammps_fdt SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(test_lammps_fdt PRIVATE ${HDF5_LIBRARIES})
target_compile_definitions(test_lammps_fdt PRIVATE EDWARDS_BIN="$<TARGET_FILE:edwards>")
# Under mpirun the restart checks wait for rank 0's files (MPI_Barrier) before every rank reads them.
if(TARGET MPI::MPI_C)
  target_link_libraries(test_lammps_fdt PRIVATE MPI::MPI_C)
  target_compile_definitions(test_lammps_fdt PRIVATE EDWARDS_TEST_MPI=1 OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
endif()
# Not a test: the measurements behind the choice not to fork through write_restart / read_restart
# (docs/lammps.md, "The forks carry the tangential springs"); run it by hand.
add_executable(restart_route_probe restart_route_probe.cpp)
target_include_directories(restart_route_probe PRIVATE ${CMAKE_SOURCE_DIR}/modules/lammps/src)
target_link_libraries(restart_route_probe PRIVATE edwards::lammps LAMMPS::lammps edwards_warnings)
# The program through the backend: `edwards shear --backend lammps` on the oracle's packing, on one
# rank and under mpirun on two (rank 0 alone prints the summary, once).
set(shear_args shear -i ${CMAKE_SOURCE_DIR}/tests/oracle/data/packing-200.data --rate 1e-3 --steps 400
  --sample-every 20 --backend lammps)
add_test(NAME test_lammps_backend_cli COMMAND edwards ${shear_args} -o ${CMAKE_CURRENT_BINARY_DIR}/cli-1.h5)
set_tests_properties(test_lammps_backend_cli PROPERTIES LABELS "oracle;integration" TIMEOUT 120
  PASS_REGULAR_EXPRESSION "backend +LAMMPS on 1 MPI rank")
# Checkpoints and restarts of `edwards shear --backend lammps`: stopped and continued in fresh
# processes, every dataset and summary.json number as the uninterrupted run's; the other
# backend's checkpoints refused.
edwards_test(test_lammps_shear test_lammps_shear.cpp LIBS edwards::protocols edwards::io fmt::fmt TIMEOUT 120)
set_tests_properties(test_lammps_shear PROPERTIES LABELS "oracle;integration")
target_compile_definitions(test_lammps_shear PRIVATE ORACLE_DATA_DIR="${CMAKE_SOURCE_DIR}/tests/oracle/data"
  EDWARDS_BIN="$<TARGET_FILE:edwards>")
target_include_directories(test_lammps_shear SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(test_lammps_shear PRIVATE ${HDF5_LIBRARIES})
add_dependencies(test_lammps_shear edwards)

# `edwards fdt --backend lammps` on a few origins (rank 0 alone prints), and what it refuses.
set(fdt_args fdt -i ${CMAKE_SOURCE_DIR}/tests/oracle/data/packing-200.data --rate 1e-3 --dt 0.02
  --transient-strain 0.01 --origins 3 --window-strain 0.02 --lags 8 -f 2e-4 --twin --no-figures --backend lammps)
add_test(NAME test_lammps_backend_fdt_cli COMMAND edwards ${fdt_args} -o ${CMAKE_CURRENT_BINARY_DIR}/fdt-1.h5)
set_tests_properties(test_lammps_backend_fdt_cli PROPERTIES LABELS "oracle;integration" TIMEOUT 120
  PASS_REGULAR_EXPRESSION "backend +LAMMPS on 1 MPI rank")
# Frictional: the forks carry the tangential springs (lammps_dynamics::fork), so --mu is run, not refused.
add_test(NAME test_lammps_backend_fdt_cli_friction COMMAND edwards ${fdt_args} --mu 0.3 -o ${CMAKE_CURRENT_BINARY_DIR}/fdt-f.h5)
set_tests_properties(test_lammps_backend_fdt_cli_friction PROPERTIES LABELS "oracle;integration" TIMEOUT 120
  PASS_REGULAR_EXPRESSION "backend +LAMMPS on 1 MPI rank")
# Checkpoints at window boundaries: the one due at step 100 is taken at the end of the transient
# (step 500), where the run also stops (--stop-after 150 is past); a fresh process continues it.
add_test(NAME test_lammps_backend_fdt_cli_checkpoint COMMAND edwards ${fdt_args} --checkpoint-every 100 --stop-after 150
  -o ${CMAKE_CURRENT_BINARY_DIR}/fdt-c.h5)
set_tests_properties(test_lammps_backend_fdt_cli_checkpoint PROPERTIES LABELS "oracle;integration" TIMEOUT 120
  FIXTURES_SETUP lammps_fdt_checkpoint PASS_REGULAR_EXPRESSION "after 500 steps: checkpoint .*continue with --restart .*fdt-c.ckpt.h5")
add_test(NAME test_lammps_backend_fdt_cli_restart COMMAND edwards ${fdt_args} --restart
  ${CMAKE_CURRENT_BINARY_DIR}/fdt-c.ckpt.h5 -o ${CMAKE_CURRENT_BINARY_DIR}/fdt-c.h5)
set_tests_properties(test_lammps_backend_fdt_cli_restart PROPERTIES LABELS "oracle;integration" TIMEOUT 120
  FIXTURES_REQUIRED lammps_fdt_checkpoint PASS_REGULAR_EXPRESSION "restarting from .*fdt-c.ckpt.h5.*lammps backend")

# The same cross-checks with LAMMPS' domain decomposition over two MPI ranks (every rank runs the
# test program; LAMMPS splits the box between them). OpenMPI refuses root without the two
# variables below (CI containers run as root); they change nothing for other users.
find_program(EDWARDS_MPIEXEC NAMES mpirun mpiexec)
if(EDWARDS_MPIEXEC)
  add_test(NAME test_lammps_backend_mpi2 COMMAND ${EDWARDS_MPIEXEC} -np 2 --oversubscribe
    $<TARGET_FILE:test_lammps_backend>
    "--test-case=*ranks mpirun started*,*positions after 1000 steps*,*perturbing force*,*batched steps*")
  set_tests_properties(test_lammps_backend_mpi2 PROPERTIES LABELS "oracle;integration;mpi" TIMEOUT 300
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
  add_test(NAME test_lammps_backend_cli_mpi2 COMMAND ${EDWARDS_MPIEXEC} -np 2 --oversubscribe $<TARGET_FILE:edwards>
    ${shear_args} -o ${CMAKE_CURRENT_BINARY_DIR}/cli-2.h5)
  set_tests_properties(test_lammps_backend_cli_mpi2 PROPERTIES LABELS "oracle;integration;mpi" TIMEOUT 120
    PASS_REGULAR_EXPRESSION "backend +LAMMPS on 2 MPI ranks"
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  # The in-process restart cases are left out under mpirun: run after run in one process they
  # hang in their first restart (the ranks' positions part; not understood yet, see
  # docs/lammps.md); the program's own restart on two ranks, a new process, is checked below.
  add_test(NAME test_lammps_fdt_mpi2 COMMAND ${EDWARDS_MPIEXEC} -np 2 --oversubscribe $<TARGET_FILE:test_lammps_fdt>
    "--test-case-exclude=*stopped and restarted*,*other engine*")
  set_tests_properties(test_lammps_fdt_mpi2 PROPERTIES LABELS "oracle;integration;mpi" TIMEOUT 300 PROCESSORS 2
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
  # shear --backend lammps stopped and continued on two ranks (every rank reads the checkpoint).
  set(shear_ckpt_args ${shear_args} --mu 0.3 --checkpoint-every 150 --checkpoint-seconds 0)
  add_test(NAME test_lammps_backend_cli_checkpoint_mpi2 COMMAND ${EDWARDS_MPIEXEC} -np 2 --oversubscribe
    $<TARGET_FILE:edwards> ${shear_ckpt_args} --stop-after 150 -o ${CMAKE_CURRENT_BINARY_DIR}/cli-c2.h5)
  set_tests_properties(test_lammps_backend_cli_checkpoint_mpi2 PROPERTIES LABELS "oracle;integration;mpi"
    TIMEOUT 120 PROCESSORS 2 FIXTURES_SETUP lammps_shear_checkpoint_mpi2
    PASS_REGULAR_EXPRESSION "stop requested at step 150: checkpoint .*continue with --restart"
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  add_test(NAME test_lammps_backend_cli_restart_mpi2 COMMAND ${EDWARDS_MPIEXEC} -np 2 --oversubscribe
    $<TARGET_FILE:edwards> ${shear_ckpt_args} --restart ${CMAKE_CURRENT_BINARY_DIR}/cli-c2.ckpt.h5
    -o ${CMAKE_CURRENT_BINARY_DIR}/cli-c2.h5)
  set_tests_properties(test_lammps_backend_cli_restart_mpi2 PROPERTIES LABELS "oracle;integration;mpi"
    TIMEOUT 120 PROCESSORS 2 FIXTURES_REQUIRED lammps_shear_checkpoint_mpi2
    PASS_REGULAR_EXPRESSION "restarting from .*cli-c2.ckpt.h5 at step 150 of 400.*backend +LAMMPS on 2 MPI ranks"
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  add_test(NAME test_lammps_backend_fdt_cli_mpi2 COMMAND ${EDWARDS_MPIEXEC} -np 2 --oversubscribe $<TARGET_FILE:edwards>
    ${fdt_args} -o ${CMAKE_CURRENT_BINARY_DIR}/fdt-2.h5)
  add_test(NAME test_lammps_backend_fdt_cli_checkpoint_mpi2 COMMAND ${EDWARDS_MPIEXEC} -np 2 --oversubscribe
    $<TARGET_FILE:edwards> ${fdt_args} --stop-after 150 -o ${CMAKE_CURRENT_BINARY_DIR}/fdt-c2.h5)
  set_tests_properties(test_lammps_backend_fdt_cli_checkpoint_mpi2 PROPERTIES LABELS "oracle;integration;mpi"
    TIMEOUT 180 PROCESSORS 2 FIXTURES_SETUP lammps_fdt_checkpoint_mpi2
    PASS_REGULAR_EXPRESSION "after 500 steps: checkpoint .*continue with --restart"
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  add_test(NAME test_lammps_backend_fdt_cli_restart_mpi2 COMMAND ${EDWARDS_MPIEXEC} -np 2 --oversubscribe
    $<TARGET_FILE:edwards> ${fdt_args} --restart ${CMAKE_CURRENT_BINARY_DIR}/fdt-c2.ckpt.h5
    -o ${CMAKE_CURRENT_BINARY_DIR}/fdt-c2.h5)
  set_tests_properties(test_lammps_backend_fdt_cli_restart_mpi2 PROPERTIES LABELS "oracle;integration;mpi"
    TIMEOUT 180 PROCESSORS 2 FIXTURES_REQUIRED lammps_fdt_checkpoint_mpi2
    PASS_REGULAR_EXPRESSION "backend +LAMMPS on 2 MPI ranks"
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  set_tests_properties(test_lammps_backend_fdt_cli_mpi2 PROPERTIES LABELS "oracle;integration;mpi" TIMEOUT 180 PROCESSORS 2
    PASS_REGULAR_EXPRESSION "backend +LAMMPS on 2 MPI ranks"
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
endif()
