# Long runs that survive (docs/reliability.md): exact restart, kills, signals, bad input,
# numerical health, determinism. The CLI tests run the `edwards` program as a child process.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test_observable_archive.cpp)
  edwards_test(test_observable_archive test_observable_archive.cpp LIBS edwards::observables LABEL unit)
endif()
foreach(t test_restart test_fdt_trajectories test_restart_anneal test_health test_bad_input test_kill test_kill_anneal test_determinism)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${t}.cpp)
    edwards_test(${t} ${t}.cpp LIBS edwards::protocols edwards::io LABEL integration TIMEOUT 600)
    target_include_directories(${t} SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
    target_link_libraries(${t} PRIVATE ${HDF5_LIBRARIES})
    target_compile_definitions(${t} PRIVATE EDWARDS_BIN="$<TARGET_FILE:edwards>")
    add_dependencies(${t} edwards)
  endif()
endforeach()
