add_library(edwards_ensembles src/auxiliary_field.cpp src/auxiliary_langevin.cpp
  src/blocked_state.cpp src/fire_minimizer.cpp src/hessian.cpp)
add_library(edwards::ensembles ALIAS edwards_ensembles)
target_include_directories(edwards_ensembles PUBLIC include)
target_link_libraries(edwards_ensembles PUBLIC edwards::dynamics edwards::forces edwards::contact
  edwards::geometry edwards::core PRIVATE edwards_warnings)
