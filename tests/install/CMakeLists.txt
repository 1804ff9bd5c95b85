# The installed package as a user meets it: `cmake --install` into a temporary prefix, then
# examples/downstream (its own project, find_package(edwards)) configured, built and run against
# that prefix. Nothing of the toolkit is rebuilt: only the downstream project's one source file.
add_test(NAME test_install_downstream
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_and_build.sh ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work
          ${PROJECT_SOURCE_DIR} ${CMAKE_CXX_COMPILER} "${CMAKE_CXX_COMPILER_LAUNCHER}" ${CMAKE_GENERATOR})
set_tests_properties(test_install_downstream PROPERTIES LABELS integration TIMEOUT 600)
