add_library(edwards_observables
  src/unwrap.cpp
  src/time_origins.cpp
  src/msd.cpp
  src/response.cpp
  src/kinetic_temperature.cpp
  src/energy.cpp
  src/pressure_tensor.cpp
  src/coordination.cpp
  src/velocity_profile.cpp
  src/archive.cpp)
add_library(edwards::observables ALIAS edwards_observables)
target_include_directories(edwards_observables PUBLIC include)
target_link_libraries(edwards_observables PUBLIC edwards::forces edwards::geometry edwards::core
  PRIVATE edwards_warnings)
