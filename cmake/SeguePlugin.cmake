# segue_add_skill_plugin(<target> <source>...)
#
# Builds a Segue skill plugin the way the conformance suite expects it: a MODULE library
# lib<target>.so that exports only `segue_entry` (hidden visibility + the SDK's version script),
# links with --no-undefined (unresolved symbols fail the build, not the load) and links segue::abi.
# C++ sources compile as C++20 (segue/plugin.hpp needs std::span), C sources as C11 (the ABI
# headers); a plain-C project (LANGUAGES C) needs only find_package(segue COMPONENTS abi).
# Link extra dependencies as usual:
#   target_link_libraries(<target> PRIVATE nlohmann_json::nlohmann_json)
# Then check it:  segue check-plugin $<TARGET_FILE:<target>>   (docs/writing-a-skill.md)
set(_SEGUE_PLUGIN_MAP ${CMAKE_CURRENT_LIST_DIR}/segue_plugin.map)

function(segue_add_skill_plugin target)
  if(NOT ARGN)
    message(FATAL_ERROR "segue_add_skill_plugin(${target}): no source files given")
  endif()
  add_library(${target} MODULE ${ARGN})
  target_link_libraries(${target} PRIVATE segue::abi)
  # Only for the languages the project enabled: a C-only project has no C++ compiler to ask.
  get_property(languages GLOBAL PROPERTY ENABLED_LANGUAGES)
  if("CXX" IN_LIST languages)
    target_compile_features(${target} PRIVATE cxx_std_20)
  endif()
  if("C" IN_LIST languages)
    target_compile_features(${target} PRIVATE c_std_11)
  endif()
  set_target_properties(${target} PROPERTIES
    PREFIX "lib"
    C_VISIBILITY_PRESET hidden
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    POSITION_INDEPENDENT_CODE ON
    LINK_DEPENDS ${_SEGUE_PLUGIN_MAP})
  target_link_options(${target} PRIVATE
    -Wl,--no-undefined
    -Wl,--version-script=${_SEGUE_PLUGIN_MAP})
endfunction()
