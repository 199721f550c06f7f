# The rogues' gallery: rogue.cpp built once per broken rule (ROGUE_<RULE>), with the flags of
# segue_add_plugin but into their own directory, so `segue plugins` never picks them up.
set(SEGUE_ROGUE_DIR ${CMAKE_CURRENT_BINARY_DIR}/lib PARENT_SCOPE)
set(rogue_dir ${CMAKE_CURRENT_BINARY_DIR}/lib)
set(SEGUE_ROGUE_TARGETS "")

# segue_add_rogue(<name> [DEFINE <macro>] [NO_VERSION_SCRIPT] [ALLOW_UNDEFINED])
function(segue_add_rogue name)
  cmake_parse_arguments(ARG "NO_VERSION_SCRIPT;ALLOW_UNDEFINED" "DEFINE" "" ${ARGN})
  set(target rogue_${name})
  add_library(${target} MODULE rogue.cpp)
  target_link_libraries(${target} PRIVATE segue::abi nlohmann_json::nlohmann_json)
  if(ARG_DEFINE)
    target_compile_definitions(${target} PRIVATE ${ARG_DEFINE})
  endif()
  set_target_properties(${target} PROPERTIES
    PREFIX "lib"
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    LIBRARY_OUTPUT_DIRECTORY ${rogue_dir})
  if(NOT ARG_ALLOW_UNDEFINED)
    target_link_options(${target} PRIVATE -Wl,--no-undefined)
  endif()
  if(NOT ARG_NO_VERSION_SCRIPT)
    target_link_options(${target} PRIVATE
      -Wl,--version-script=${PROJECT_SOURCE_DIR}/sdk/cmake/segue_plugin.map)
  endif()
  # Rogues break rules on purpose; keep only the warnings that do not fight that.
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror -Wno-unused-parameter)
  set(SEGUE_ROGUE_TARGETS ${SEGUE_ROGUE_TARGETS} ${target} PARENT_SCOPE)
endfunction()

segue_add_rogue(none)
segue_add_rogue(segfault DEFINE ROGUE_SEGFAULT)
segue_add_rogue(throw DEFINE ROGUE_THROW)
segue_add_rogue(nan DEFINE ROGUE_NAN)
segue_add_rogue(write_past_buffer DEFINE ROGUE_WRITE_PAST_BUFFER)
segue_add_rogue(allocate DEFINE ROGUE_ALLOCATE)
segue_add_rogue(wrong_abi_major DEFINE ROGUE_WRONG_ABI_MAJOR)
segue_add_rogue(duplicate_ids DEFINE ROGUE_DUPLICATE_IDS)
segue_add_rogue(hang DEFINE ROGUE_HANG)
segue_add_rogue(modify_input DEFINE ROGUE_MODIFY_INPUT)
segue_add_rogue(global_state DEFINE ROGUE_GLOBAL_STATE)
segue_add_rogue(extra_export DEFINE ROGUE_EXTRA_EXPORT NO_VERSION_SCRIPT)
segue_add_rogue(undefined_symbol DEFINE ROGUE_UNDEFINED_SYMBOL ALLOW_UNDEFINED)
segue_add_rogue(any_factory DEFINE ROGUE_ANY_FACTORY)
segue_add_rogue(null_deinit DEFINE ROGUE_NULL_DEINIT)
segue_add_rogue(ignore_arguments DEFINE ROGUE_IGNORE_ARGUMENTS)
segue_add_rogue(broken_reset DEFINE ROGUE_BROKEN_RESET)
segue_add_rogue(abort_in_create DEFINE ROGUE_ABORT_IN_CREATE)
segue_add_rogue(accept_bad_config DEFINE ROGUE_ACCEPT_BAD_CONFIG)
segue_add_rogue(leak DEFINE ROGUE_LEAK)
segue_add_rogue(slow DEFINE ROGUE_SLOW)
segue_add_rogue(grow_memory DEFINE ROGUE_GROW_MEMORY)
# Linked with --no-undefined against a library that is then on no loader path (tests/host).
segue_add_rogue(missing_dependency DEFINE ROGUE_MISSING_DEPENDENCY)
target_link_libraries(rogue_missing_dependency PRIVATE segue_test_gone)
set_target_properties(rogue_missing_dependency PROPERTIES SKIP_BUILD_RPATH ON)
set(SEGUE_ROGUE_TARGETS ${SEGUE_ROGUE_TARGETS} PARENT_SCOPE)
