# libFuzzer targets for the readers (scripts/fuzz.sh builds them in build-fuzz with clang and runs
# them). libFuzzer comes with clang only, so other compilers skip this directory.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES Clang)
  return()
endif()
set(edwards_fuzz_sanitizers -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
foreach(f fuzz_lammps_data fuzz_snapshot_bytes fuzz_checkpoint_bytes fuzz_snapshot_fields fuzz_checkpoint_fields)
  add_executable(${f} ${f}.cpp)
  target_compile_options(${f} PRIVATE ${edwards_fuzz_sanitizers} -fno-omit-frame-pointer)
  target_link_options(${f} PRIVATE ${edwards_fuzz_sanitizers})
  target_link_libraries(${f} PRIVATE edwards::io)
endforeach()
# The field fuzzers build valid files and damage them through the module's private HDF5 helpers.
foreach(f fuzz_snapshot_fields fuzz_checkpoint_fields)
  target_include_directories(${f} SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
  target_include_directories(${f} PRIVATE ${CMAKE_SOURCE_DIR}/modules/io/src ${CMAKE_SOURCE_DIR}/tests/io)
  target_link_libraries(${f} PRIVATE ${HDF5_LIBRARIES})
endforeach()
# A helper that writes the HDF5 seed inputs (scripts/fuzz.sh --make-corpus).
add_executable(fuzz_make_corpus fuzz_make_corpus.cpp)
target_include_directories(fuzz_make_corpus PRIVATE ${CMAKE_SOURCE_DIR}/tests/io)
target_link_libraries(fuzz_make_corpus PRIVATE edwards::io)
