# The LAMMPS backend (lammps_dynamics): optional. Built when Debian's liblammps-dev (and the MPI
# it was built with, libopenmpi-dev) is installed; everything else builds and tests without it.
# EDWARDS_LAMMPS=OFF leaves it out even when LAMMPS is there.
option(EDWARDS_LAMMPS "Build the LAMMPS backend when liblammps-dev is installed" ON)
if(NOT EDWARDS_LAMMPS)
  return()
endif()
find_package(LAMMPS CONFIG QUIET)
if(NOT TARGET LAMMPS::lammps)
  message(STATUS "edwards: LAMMPS library not found (apt-get install liblammps-dev libopenmpi-dev): "
                 "the LAMMPS backend is not built and its tests are skipped")
  return()
endif()
message(STATUS "edwards: LAMMPS backend enabled (${LAMMPS_DIR})")
# Visible to tests/lammps_backend too (its restart_route_probe includes LAMMPS' headers).
set_target_properties(LAMMPS::lammps PROPERTIES IMPORTED_GLOBAL TRUE)
add_library(edwards_lammps src/lammps_dynamics.cpp src/lammps_springs.cpp)
add_library(edwards::lammps ALIAS edwards_lammps)
target_include_directories(edwards_lammps PUBLIC include)
# LAMMPS' headers (library.h; the C++ classes in src/lammps_springs.cpp only) stay private: the
# public header exposes no LAMMPS type.
target_link_libraries(edwards_lammps PUBLIC edwards::dynamics edwards::io PRIVATE LAMMPS::lammps fmt::fmt edwards_warnings)
