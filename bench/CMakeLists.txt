# edwards_bench: speed against LAMMPS on the same packing (not a test; run bench/run.sh).
add_library(edwards_bench_support STATIC edwards_run.cpp lammps_run.cpp packing_cache.cpp)
target_include_directories(edwards_bench_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(edwards_bench_support PUBLIC edwards::protocols edwards::dynamics edwards::ensembles fmt::fmt
  edwards::io PRIVATE edwards_warnings)

add_executable(edwards_bench edwards_bench.cpp)
target_link_libraries(edwards_bench PRIVATE edwards_bench_support CLI11::CLI11 edwards_warnings)
target_compile_definitions(edwards_bench PRIVATE EDWARDS_BENCH_DECKS="${CMAKE_CURRENT_SOURCE_DIR}/lammps")
set_target_properties(edwards_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

add_executable(parallel_overhead parallel_overhead.cpp)
target_link_libraries(parallel_overhead PRIVATE edwards::core edwards_warnings)
set_target_properties(parallel_overhead PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
