# Only this generated source carries the git version, rewritten at every build when `git describe`
# changes (cmake/write_version.cmake): a commit recompiles one file.
set(EDWARDS_VERSION_CPP ${CMAKE_CURRENT_BINARY_DIR}/version.cpp)
add_custom_target(edwards_version
  COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_SOURCE_DIR} -DIN=${CMAKE_CURRENT_SOURCE_DIR}/version.cpp.in
          -DOUT=${EDWARDS_VERSION_CPP} -DPROJECT_VERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/write_version.cmake
  BYPRODUCTS ${EDWARDS_VERSION_CPP}
  COMMENT "code version from git describe")
add_library(edwards_core src/units.cpp src/parallel.cpp src/ranks.cpp src/rng.cpp ${CMAKE_CURRENT_BINARY_DIR}/version.cpp)
add_dependencies(edwards_core edwards_version)
add_library(edwards::core ALIAS edwards_core)
target_include_directories(edwards_core PUBLIC include ${RANDOM123_INCLUDE_DIR})
target_link_libraries(edwards_core PUBLIC Eigen3::Eigen fmt::fmt Threads::Threads PRIVATE edwards_warnings Boost::headers)
