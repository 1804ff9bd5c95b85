# Teaching examples: each NN_<name>.cpp is one small program that builds as `example_NN_<name>`
# and runs as a ctest test (labels examples, integration) that fails when its physics check
# fails. `ctest -L examples` runs them all; see examples/README.md for what each one teaches.
function(edwards_example name)
  cmake_parse_arguments(E "" "TIMEOUT" "LIBS" ${ARGN})
  add_executable(example_${name} ${name}.cpp)
  target_link_libraries(example_${name} PRIVATE edwards_warnings fmt::fmt ${E_LIBS})
  set_target_properties(example_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/examples)
  add_test(NAME example_${name} COMMAND example_${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  if(NOT E_TIMEOUT)
    set(E_TIMEOUT 120)
  endif()
  set_tests_properties(example_${name} PROPERTIES LABELS "examples;integration" TIMEOUT ${E_TIMEOUT})
endfunction()

edwards_example(01_two_grain_contact LIBS edwards::forces edwards::contact)
edwards_example(02_lees_edwards LIBS edwards::geometry)
edwards_example(03_pack_and_shear LIBS edwards::protocols)
edwards_example(04_custom_contact_law LIBS edwards::dynamics edwards::forces)
edwards_example(05_custom_observable LIBS edwards::protocols edwards::io)
edwards_example(06_custom_ensemble LIBS edwards::protocols edwards::analysis)
edwards_example(07_fdt_analysis LIBS edwards::analysis edwards::core)
