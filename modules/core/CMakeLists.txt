# Only this generated source carries the git version: a commit recompiles one file.
configure_file(version.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/version.cpp @ONLY)
add_library(edwards_core src/units.cpp src/parallel.cpp src/ranks.cpp ${CMAKE_CURRENT_BINARY_DIR}/version.cpp)
add_library(edwards::core ALIAS edwards_core)
target_include_directories(edwards_core PUBLIC include ${RANDOM123_INCLUDE_DIR})
target_link_libraries(edwards_core PUBLIC Eigen3::Eigen fmt::fmt Threads::Threads PRIVATE edwards_warnings)
