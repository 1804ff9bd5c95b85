cmake_minimum_required(VERSION 3.25)
project(edwards VERSION 0.1.0 LANGUAGES C CXX)

# Why each dependency is here: docs/dependencies.md.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

option(EDWARDS_WERROR "Treat warnings as errors (CI)" OFF)
option(EDWARDS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(EDWARDS_NATIVE "Tune for the build machine (-march=native)" OFF)

add_library(edwards_warnings INTERFACE)
target_compile_options(edwards_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion $<$<BOOL:${EDWARDS_WERROR}>:-Werror>)
if(EDWARDS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# sqrt as one instruction: without this each call checks its argument to set errno, which
# nothing here reads (results are unchanged; the contact loop takes three square roots).
add_compile_options(-fno-math-errno)
# Lets GCC if-convert and vectorise the contact law over a block of contacts (branch-free on
# selects, forces/contact_block.hpp): with trapping math it keeps a division or product used on
# one side of a select inside a branch, in case it traps. Nothing here enables floating-point
# traps, and the results are the same bits (docs/performance.md).
add_compile_options(-fno-trapping-math)
if(EDWARDS_NATIVE)
  add_compile_options(-march=native)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(doctest REQUIRED)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Boost 1.74 REQUIRED)  # header-only: Boost.Math (analysis/significance), Boost.Random (core/rng)
find_path(RANDOM123_INCLUDE_DIR Random123/philox.h REQUIRED)

# The code version recorded in every output file: modules/core writes it at every build
# (cmake/write_version.cmake).

enable_testing()

# Modules in dependency order (no cycles): each is one CMake target edwards::<name>.
foreach(module core mpi geometry contact forces dynamics observables ensembles analysis io lammps protocols)
  if(EXISTS ${CMAKE_SOURCE_DIR}/modules/${module}/CMakeLists.txt)
    add_subdirectory(modules/${module})
  endif()
endforeach()

add_subdirectory(apps)
# `cmake --install`: the CMake package and pkg-config file for downstream projects.
include(cmake/edwards_install.cmake)
add_subdirectory(tests)
if(EXISTS ${CMAKE_SOURCE_DIR}/examples/CMakeLists.txt)
  add_subdirectory(examples)
endif()
if(EXISTS ${CMAKE_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
if(EXISTS ${CMAKE_SOURCE_DIR}/fuzz/CMakeLists.txt)
  add_subdirectory(fuzz)
endif()
