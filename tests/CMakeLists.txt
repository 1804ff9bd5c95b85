# Tiers: unit/ (contracts, closed forms), integration/ (whole runs, files, CLI),
# validation/ (statistical, long: ctest -L validation). Each test file is one doctest binary.
add_library(edwards_test_main STATIC test_main.cpp)
target_link_libraries(edwards_test_main PUBLIC doctest::doctest Eigen3::Eigen)
# test_support.hpp (scratch directories, bit-for-bit comparisons) for every test directory.
target_include_directories(edwards_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

function(edwards_test name source)
  cmake_parse_arguments(T "" "LABEL;TIMEOUT" "LIBS" ${ARGN})
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE edwards_test_main edwards_warnings ${T_LIBS})
  add_test(NAME ${name} COMMAND ${name})
  if(NOT T_LABEL)
    set(T_LABEL unit)
  endif()
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  set_tests_properties(${name} PROPERTIES LABELS ${T_LABEL} TIMEOUT ${T_TIMEOUT})
endfunction()

file(GLOB edwards_test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${edwards_test_dirs})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
