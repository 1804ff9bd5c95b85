# Edwards' measure by population annealing (`edwards population`): a scaled-down run of the
# whole experiment, identical on 1 and 2 threads, and continued bit for bit after a stop.
edwards_test(test_population_experiment test_population_experiment.cpp LIBS edwards::protocols edwards::io
  nlohmann_json::nlohmann_json
  LABEL integration TIMEOUT 300)
