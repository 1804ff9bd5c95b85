configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/edwards/core/version.hpp @ONLY)
add_library(edwards_core src/units.cpp src/parallel.cpp)
add_library(edwards::core ALIAS edwards_core)
target_include_directories(edwards_core PUBLIC include ${CMAKE_CURRENT_BINARY_DIR}/include
  ${RANDOM123_INCLUDE_DIR})
target_link_libraries(edwards_core PUBLIC Eigen3::Eigen fmt::fmt Threads::Threads PRIVATE edwards_warnings)
