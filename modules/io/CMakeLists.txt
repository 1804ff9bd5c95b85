# HDF5 (H5MD layout) snapshots and trajectories, checkpoints, LAMMPS data files.
file(GLOB io_sources CONFIGURE_DEPENDS src/*.cpp)
add_library(edwards_io ${io_sources})
add_library(edwards::io ALIAS edwards_io)
target_include_directories(edwards_io PUBLIC include PRIVATE src)
# HDF5 headers are private: the public headers do not expose hid_t. Linked through FindHDF5's
# imported target, so that the installed package names it (hdf5::hdf5, found again by
# edwardsConfig.cmake) rather than this machine's library paths.
target_include_directories(edwards_io SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(edwards_io PRIVATE ${HDF5_DEFINITIONS})
target_link_libraries(edwards_io PUBLIC edwards::core edwards::geometry PRIVATE hdf5::hdf5 edwards_warnings)
