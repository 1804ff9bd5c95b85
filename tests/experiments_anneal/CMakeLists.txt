# The Edwards-temperature experiment (`edwards anneal`): analysis and option contracts (unit), and
# a scaled-down run of the whole protocol with its output file (integration).
edwards_test(test_anneal_analysis test_anneal_analysis.cpp LIBS edwards::protocols)
edwards_test(test_anneal_experiment test_anneal_experiment.cpp LIBS edwards::protocols edwards::io nlohmann_json::nlohmann_json
  LABEL integration
  TIMEOUT 300)
