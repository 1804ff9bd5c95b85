edwards_test(test_langevin_dynamics test_langevin_dynamics.cpp LIBS edwards::observables edwards::dynamics edwards::analysis)
# The calibration of the Einstein-relation temperature: ~0.6 M steps of 128 grains (~15 s of cpu, ~30 s wall at load 10 on 2 cores).
edwards_test(test_fdt_calibration test_fdt_calibration.cpp LIBS edwards::observables edwards::dynamics edwards::analysis
             LABEL integration TIMEOUT 300)
# run_fdt on a small sheared packing, few origins: the file layout and the refusals (~seconds).
edwards_test(test_run_fdt test_run_fdt.cpp LIBS edwards::protocols edwards::io edwards::analysis LABEL integration)
# pool_fdt on two small runs: one input is its run, two pool by trajectory, refusals (~seconds).
edwards_test(test_fdt_pool test_fdt_pool.cpp LIBS edwards::protocols edwards::io edwards::analysis nlohmann_json::nlohmann_json
             LABEL integration)
# The error bars against the scatter over 8 independent trajectories of a 200-grain packing
# (~0.45 M steps, ~14 s of cpu, ~21 s wall on a loaded machine); the validation build runs 16
# trajectories at the reproduction's rate (~8 M steps).
edwards_test(test_fdt_errors test_fdt_errors.cpp LIBS edwards::protocols edwards::io edwards::analysis LABEL integration)
edwards_test(test_fdt_errors_validation test_fdt_errors.cpp LIBS edwards::protocols edwards::io edwards::analysis
             LABEL validation TIMEOUT 3600)
target_compile_definitions(test_fdt_errors_validation PRIVATE EDWARDS_FDT_ERRORS_VALIDATION)
