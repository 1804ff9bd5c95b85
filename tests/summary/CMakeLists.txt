# summary.json: the shared writer (header, null for NaN, atomic write, bad pointers named) and the
# summaries of pack, shear and fdt checked against the HDF5 files they sit beside (~seconds).
edwards_test(test_summary_json test_summary_json.cpp LIBS edwards::protocols edwards::io nlohmann_json::nlohmann_json
             LABEL integration)
