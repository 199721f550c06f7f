# Helpers shared by every Segue target.

# Our own code compiles warning-free: -Wall -Wextra -Wpedantic -Werror.
function(segue_strict_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Werror)
  if(SEGUE_NATIVE)
    # g++ 12 raises a false -Wmaybe-uninitialized inside avx512fintrin.h through Eigen.
    target_compile_options(${target} PRIVATE -march=native -Wno-maybe-uninitialized)
  endif()
endfunction()

# A skill plugin: a MODULE library that exports only `segue_entry` (hidden visibility + version
# script), links with --no-undefined, and lands in the build tree's plugin directory.
function(segue_add_plugin target)
  add_library(${target} MODULE ${ARGN})
  target_link_libraries(${target} PRIVATE segue::abi)
  set_target_properties(${target} PROPERTIES
    PREFIX "lib"
    C_VISIBILITY_PRESET hidden
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    LIBRARY_OUTPUT_DIRECTORY ${SEGUE_BUILD_PLUGIN_DIR})
  target_link_options(${target} PRIVATE
    -Wl,--no-undefined
    -Wl,--version-script=${PROJECT_SOURCE_DIR}/sdk/cmake/segue_plugin.map)
  segue_strict_warnings(${target})
endfunction()

# One SDK library per folder of sdk/src: STATIC, strict warnings, public headers in sdk/include.
# Usage: segue_add_library(<module> SOURCES ... DEPENDS ...)
function(segue_add_library module)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  set(target segue_${module})
  if(ARG_SOURCES)
    add_library(${target} STATIC ${ARG_SOURCES})
    target_link_libraries(${target} PUBLIC segue::abi ${ARG_DEPENDS})
    # The build's Eigen setting (CMakeLists.txt), for the programs linking an installed SDK.
    target_compile_definitions(${target} INTERFACE EIGEN_RUNTIME_NO_MALLOC)
    segue_strict_warnings(${target})
  else()
    add_library(${target} INTERFACE)
    target_link_libraries(${target} INTERFACE segue::abi ${ARG_DEPENDS})
  endif()
  add_library(segue::${module} ALIAS ${target})
endfunction()
