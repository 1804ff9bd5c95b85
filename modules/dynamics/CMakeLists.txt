add_library(edwards_dynamics INTERFACE)
add_library(edwards::dynamics ALIAS edwards_dynamics)
target_include_directories(edwards_dynamics INTERFACE include)
target_link_libraries(edwards_dynamics INTERFACE edwards::forces)
