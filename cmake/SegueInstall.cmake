# Install rules (included last by the top-level CMakeLists.txt, when every target exists):
#   include/segue/...                     the C ABI and C++ headers
#   lib/libsegue_*.a                      the SDK libraries, exported as segue::<module>
#   lib/cmake/segue/                      segueConfig.cmake, version file, targets, SeguePlugin.cmake:
#                                         segueAbiTargets.cmake (component abi: segue::abi, no
#                                         dependency), segueTargets.cmake (component sdk: the rest)
#   lib/pkgconfig/segue.pc, segue-abi.pc  pkg-config (relocatable: paths relative to the .pc file)
#   bin/segue                             the command line tool
#   libexec/segue/                        segue-check-child + libsegue_alloc_counter.so (check-plugin),
#                                         segue-skill-host (isolated skills)
#   lib/segue/plugins/                    the bundled skill plugins
include(CMakePackageConfigHelpers)

set(SEGUE_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/segue)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/sdk/include/segue DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# ---- the ABI (header-only, no dependency): its own export file, for find_package(segue COMPONENTS abi)
set_target_properties(segue_abi PROPERTIES EXPORT_NAME abi)
install(TARGETS segue_abi EXPORT segueAbiTargets INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT segueAbiTargets NAMESPACE segue:: DESTINATION ${SEGUE_INSTALL_CMAKEDIR})

# ---- SDK libraries: exported as segue::qp, ..., segue::sdk (they link segue::abi of the file above)
set(segue_modules files qp geometry compose robot host conformance weights train exec task report)
set(segue_export_targets segue_sdk)
set(segue_pc_libs "")
foreach(module ${segue_modules})
  if(TARGET segue_${module})
    list(APPEND segue_export_targets segue_${module})
    get_target_property(type segue_${module} TYPE)
    if(type STREQUAL "STATIC_LIBRARY")
      list(PREPEND segue_pc_libs "-lsegue_${module}") # dependents before their dependencies
    endif()
  endif()
endforeach()
foreach(target ${segue_export_targets})
  string(REPLACE "segue_" "" export_name ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${export_name})
endforeach()
install(TARGETS ${segue_export_targets} EXPORT segueTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT segueTargets NAMESPACE segue:: DESTINATION ${SEGUE_INSTALL_CMAKEDIR})

# ---- programs ----
install(TARGETS segue RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS segue-check-child segue-skill-host RUNTIME DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/segue)
install(TARGETS segue_alloc_counter LIBRARY DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/segue)

# ---- bundled plugins: every MODULE library defined under plugins/ ----
get_property(segue_plugin_dirs DIRECTORY ${PROJECT_SOURCE_DIR}/plugins PROPERTY SUBDIRECTORIES)
foreach(dir ${segue_plugin_dirs})
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(target ${targets})
    get_target_property(type ${target} TYPE)
    if(type STREQUAL "MODULE_LIBRARY")
      install(TARGETS ${target} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/segue/plugins)
    endif()
  endforeach()
endforeach()

# ---- CMake package ----
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/segueConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/segueConfig.cmake
  INSTALL_DESTINATION ${SEGUE_INSTALL_CMAKEDIR}
  PATH_VARS CMAKE_INSTALL_INCLUDEDIR CMAKE_INSTALL_LIBDIR CMAKE_INSTALL_BINDIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/segueConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion) # 0.x: a minor bump may break
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/segueConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/segueConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/SeguePlugin.cmake
              ${PROJECT_SOURCE_DIR}/sdk/cmake/segue_plugin.map
        DESTINATION ${SEGUE_INSTALL_CMAKEDIR})

# ---- pkg-config: segue.pc (the SDK) and segue-abi.pc (the ABI headers only, no Requires) ----
# The flags for a plugin built without CMake, in both files: plugin_cflags are valid for C and C++,
# plugin_cxxflags add what the C++ helper (segue/plugin.hpp) needs.
set(SEGUE_PC_PLUGIN_CFLAGS "-fPIC -fvisibility=hidden")
set(SEGUE_PC_PLUGIN_CXXFLAGS "-std=c++20 ${SEGUE_PC_PLUGIN_CFLAGS} -fvisibility-inlines-hidden")
set(SEGUE_PC_PLUGIN_LDFLAGS
    "-Wl,--no-undefined -Wl,--version-script=\${libdir}/cmake/segue/segue_plugin.map")
list(JOIN segue_pc_libs " " SEGUE_PC_LIBS)
foreach(pc segue segue-abi)
  configure_file(${PROJECT_SOURCE_DIR}/cmake/${pc}.pc.in ${CMAKE_CURRENT_BINARY_DIR}/${pc}.pc @ONLY)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/${pc}.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endforeach()
