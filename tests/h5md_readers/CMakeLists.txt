# Standard H5MD readers open what `edwards` writes: every kind of trajectory file (pack, shear,
# fdt, anneal, population, from short runs of the real program) through MDAnalysis' H5MDReader, checked
# frame by frame against h5py. Skipped (exit 77) when Debian's python3-mdanalysis is absent.
add_test(NAME test_h5md_mdanalysis
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_readers.sh $<TARGET_FILE:edwards> ${CMAKE_CURRENT_BINARY_DIR}/files
          ${PROJECT_SOURCE_DIR})
set_tests_properties(test_h5md_mdanalysis PROPERTIES LABELS integration TIMEOUT 300 SKIP_RETURN_CODE 77)
