# One program, `edwards`, one source file per subcommand (cmd_<name>.cpp). Each file registers
# its subcommand with the registry at static-initialisation time, so adding a subcommand is
# adding a file.
file(GLOB edwards_commands CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/edwards/cmd_*.cpp)
add_executable(edwards edwards/main.cpp edwards/registry.cpp edwards/figures.cpp edwards/subprocess.cpp
  edwards/ranks_setup.cpp edwards/shear_lammps.cpp edwards/reproduce_plan.cpp ${edwards_commands})
target_compile_definitions(edwards PRIVATE EDWARDS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_include_directories(edwards PRIVATE edwards)
target_link_libraries(edwards PRIVATE edwards_warnings CLI11::CLI11 fmt::fmt spdlog::spdlog
  edwards::core edwards::dynamics
  $<TARGET_NAME_IF_EXISTS:edwards::io> $<TARGET_NAME_IF_EXISTS:edwards::protocols>
  $<TARGET_NAME_IF_EXISTS:edwards::observables> $<TARGET_NAME_IF_EXISTS:edwards::analysis>
  $<TARGET_NAME_IF_EXISTS:edwards::ensembles>)
# The LAMMPS backend (`shear --backend lammps`) when modules/lammps was built.
if(TARGET edwards::lammps)
  target_link_libraries(edwards PRIVATE edwards::lammps)
  target_compile_definitions(edwards PRIVATE EDWARDS_HAVE_LAMMPS)
endif()
set_target_properties(edwards PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# The MPI rank group (fdt and sweep over mpirun ranks) when modules/mpi was built.
if(TARGET edwards::mpi)
  target_link_libraries(edwards PRIVATE edwards::mpi)
  target_compile_definitions(edwards PRIVATE EDWARDS_HAVE_MPI)
endif()
