# A project of your own on top of an installed edwards: copy this directory, then
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<where edwards is installed>
#   cmake --build build && build/overdamped_shear
# It is deliberately not part of edwards' own build: it sees the toolkit only through
# find_package, as any user's project does (tests/install builds it against an install).
cmake_minimum_required(VERSION 3.25)
project(edwards_downstream LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(edwards 0.1 REQUIRED)

add_executable(overdamped_shear overdamped_shear.cpp)
# protocols for the packing, io for the HDF5 file; each brings the modules it depends on.
target_link_libraries(overdamped_shear PRIVATE edwards::protocols edwards::io)
target_compile_options(overdamped_shear PRIVATE -Wall -Wextra -Wpedantic)
