add_library(edwards_geometry src/neighbor_list.cpp)
add_library(edwards::geometry ALIAS edwards_geometry)
target_include_directories(edwards_geometry PUBLIC include)
target_link_libraries(edwards_geometry PUBLIC edwards::core PRIVATE edwards_warnings)
