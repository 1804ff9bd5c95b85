# The MPI rank group (edwards::mpi): optional. Built when an MPI library for C is found (Debian's
# libopenmpi-dev, which scripts/setup.sh installs for LAMMPS anyway); the `edwards` program then
# spreads fdt's trajectories and sweep's points over the ranks of `mpirun -np P`. Without it
# everything builds and runs on one process as before. EDWARDS_MPI=OFF leaves it out.
option(EDWARDS_MPI "Build the MPI rank group (fdt and sweep over mpirun ranks) when MPI is installed" ON)
if(NOT EDWARDS_MPI)
  return()
endif()
find_package(MPI COMPONENTS C QUIET)
if(NOT TARGET MPI::MPI_C)
  message(STATUS "edwards: MPI not found (apt-get install libopenmpi-dev): fdt and sweep run on one process, "
                 "the MPI ensemble test is skipped")
  return()
endif()
message(STATUS "edwards: MPI rank group enabled (MPI ${MPI_C_VERSION}, ${MPI_C_LIB_NAMES})")
add_library(edwards_mpi src/mpi_ranks.cpp)
add_library(edwards::mpi ALIAS edwards_mpi)
target_include_directories(edwards_mpi PUBLIC include)
# mpi.h stays private: the public header exposes only edwards::rank_group.
target_link_libraries(edwards_mpi PUBLIC edwards::core PRIVATE MPI::MPI_C edwards_warnings)
# Only MPI's C interface is used: OpenMPI's mpi.h otherwise pulls in its C++ bindings, whose
# symbols live in libmpi_cxx, which MPI::MPI_C does not link (LAMMPS brought it in by chance).
target_compile_definitions(edwards_mpi PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
