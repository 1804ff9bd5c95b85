add_library(edwards_forces INTERFACE)
add_library(edwards::forces ALIAS edwards_forces)
target_include_directories(edwards_forces INTERFACE include)
target_link_libraries(edwards_forces INTERFACE edwards::contact edwards::geometry)
