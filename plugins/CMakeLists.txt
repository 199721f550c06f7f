# Bundled skill plugins: each a MODULE library built only against sdk/include (segue::abi and the
# header-only authoring helper), exporting nothing but `segue_entry`; code they share lives in
# support/ and the learning algorithms in static libraries of their own, linked into the plugin and
# directly into their tests (tests/skills).

# A STATIC library for plugins: position-independent, hidden visibility (a plugin that links it
# still exports only `segue_entry`), strict warnings; plugins/ is on its users' include path ("support/model_tag.hpp").
function(segue_add_plugin_library target)
  add_library(${target} STATIC ${ARGN})
  set_target_properties(${target} PROPERTIES
    POSITION_INDEPENDENT_CODE ON
    C_VISIBILITY_PRESET hidden
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  target_include_directories(${target} PUBLIC ${CMAKE_CURRENT_FUNCTION_LIST_DIR})
  segue_strict_warnings(${target})
endfunction()

add_subdirectory(support)
file(GLOB plugin_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${plugin_dirs})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt AND NOT dir MATCHES "/support$")
    add_subdirectory(${dir})
  endif()
endforeach()
