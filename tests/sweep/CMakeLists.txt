# `edwards sweep` end to end: a tiny sweep through the real binary (child processes, files).
edwards_test(test_sweep test_sweep.cpp LIBS edwards::io fmt::fmt nlohmann_json::nlohmann_json LABEL integration TIMEOUT 300)
add_dependencies(test_sweep edwards)
target_compile_definitions(test_sweep PRIVATE EDWARDS_BINARY="$<TARGET_FILE:edwards>"
  SWEEP_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/sweep-runs")
