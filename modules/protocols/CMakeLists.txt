# One folder per experiment under src/ (anneal/, population/, ...), shared glue at the top.
file(GLOB_RECURSE protocol_sources CONFIGURE_DEPENDS src/*.cpp)
add_library(edwards_protocols ${protocol_sources})
add_library(edwards::protocols ALIAS edwards_protocols)
target_include_directories(edwards_protocols PUBLIC include)
target_link_libraries(edwards_protocols PUBLIC edwards::dynamics edwards::contact edwards::observables fmt::fmt spdlog::spdlog
  $<TARGET_NAME_IF_EXISTS:edwards::io> $<TARGET_NAME_IF_EXISTS:edwards::observables>
  $<TARGET_NAME_IF_EXISTS:edwards::analysis> $<TARGET_NAME_IF_EXISTS:edwards::ensembles>
  PRIVATE edwards_warnings nlohmann_json::nlohmann_json)
