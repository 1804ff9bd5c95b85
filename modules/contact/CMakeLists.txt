add_library(edwards_contact INTERFACE)
add_library(edwards::contact ALIAS edwards_contact)
target_include_directories(edwards_contact INTERFACE include)
target_link_libraries(edwards_contact INTERFACE edwards::core)
