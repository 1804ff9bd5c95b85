# `cmake --install build --prefix DIR`: headers, the module libraries, the `edwards` program, a
# CMake package (edwardsConfig.cmake, edwardsConfigVersion.cmake, targets edwards::core ...
# edwards::protocols) and a pkg-config file (edwards.pc). A downstream project then uses
# find_package(edwards REQUIRED) (examples/downstream, tests/install).
#
# The modules declare their targets for the build tree only (include directories given as source
# paths, edwards_warnings linked privately); this file, included after them, gives each target
# its installed form, so that no module's CMakeLists.txt has to know about installing.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(edwards_install_cmakedir ${CMAKE_INSTALL_LIBDIR}/cmake/edwards)
set(edwards_installed_modules)
foreach(module core geometry contact forces dynamics observables ensembles analysis io protocols)
  set(t edwards_${module})
  if(NOT TARGET ${t})
    continue()
  endif()
  list(APPEND edwards_installed_modules ${module})
  # Exported as edwards::<module>, the name the build tree's ALIAS already has.
  set_target_properties(${t} PROPERTIES EXPORT_NAME ${module})
  # Source and build paths are for the build tree; installed headers are all under include/.
  # (Random123's directory goes too: the package config finds it again on the user's machine.)
  get_target_property(dirs ${t} INTERFACE_INCLUDE_DIRECTORIES)
  set(interface_dirs)
  foreach(d IN LISTS dirs)
    list(APPEND interface_dirs "$<BUILD_INTERFACE:${d}>")
  endforeach()
  list(APPEND interface_dirs "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
  set_property(TARGET ${t} PROPERTY INTERFACE_INCLUDE_DIRECTORIES "${interface_dirs}")
  # A static library lists its private dependencies for linking ($<LINK_ONLY:...>). Those that
  # are header-only interface targets with nothing to link (edwards_warnings' flags, a JSON
  # library used inside a .cpp) give a user nothing but a package to find: they are left out.
  get_target_property(links ${t} INTERFACE_LINK_LIBRARIES)
  if(links)
    set(kept)
    foreach(item IN LISTS links)
      # (Two ifs: ${CMAKE_MATCH_1} in the same if() would be read before MATCHES sets it.)
      if(item MATCHES "^[$]<LINK_ONLY:(.+)>$")
        set(dep ${CMAKE_MATCH_1})
        if(TARGET ${dep})
          get_target_property(type ${dep} TYPE)
          get_target_property(nested ${dep} INTERFACE_LINK_LIBRARIES)
          if(type STREQUAL "INTERFACE_LIBRARY" AND NOT nested)
            continue()
          endif()
        endif()
      endif()
      list(APPEND kept "${item}")
    endforeach()
    set_property(TARGET ${t} PROPERTY INTERFACE_LINK_LIBRARIES "${kept}")
  endif()
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/modules/${module}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(TARGETS ${t} EXPORT edwards_targets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endforeach()
install(TARGETS edwards RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

install(EXPORT edwards_targets NAMESPACE edwards:: FILE edwardsTargets.cmake DESTINATION ${edwards_install_cmakedir})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/edwardsConfig.cmake.in
  ${PROJECT_BINARY_DIR}/edwardsConfig.cmake INSTALL_DESTINATION ${edwards_install_cmakedir})
# 0.x: a minor version may change the API, so only the same minor version is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/edwardsConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/edwardsConfig.cmake ${PROJECT_BINARY_DIR}/edwardsConfigVersion.cmake
  DESTINATION ${edwards_install_cmakedir})

# pkg-config: the static libraries in link order (dependents first), then what they need.
set(edwards_pc_libs)
foreach(module protocols ensembles analysis io observables geometry core)
  if(TARGET edwards_${module})
    string(APPEND edwards_pc_libs " -ledwards_${module}")
  endif()
endforeach()
file(RELATIVE_PATH edwards_pc_up /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
configure_file(${PROJECT_SOURCE_DIR}/cmake/edwards.pc.in ${PROJECT_BINARY_DIR}/edwards.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/edwards.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
