# The conformance suite behind `segue check-plugin` (docs/conformance.md). It loads plugins with
# dlopen directly (not through segue::host's loader) so that it can observe every ABI call; the
# descriptor rules are segue::host's (host::descriptor_problems), the same as loading applies.
segue_add_library(conformance
  SOURCES checks.cpp elf_exports.cpp plugin_session.cpp library_checks.cpp skill_checks.cpp
          check_one.cpp runner.cpp report.cpp
  DEPENDS segue::host fmt::fmt nlohmann_json::nlohmann_json Threads::Threads ${CMAKE_DL_LIBS})

# The child that runs one check (and the plugin code) in a disposable process.
add_executable(segue-check-child child_main.cpp)
target_link_libraries(segue-check-child PRIVATE segue::conformance)
segue_strict_warnings(segue-check-child)

# The LD_PRELOAD allocation counter, preloaded into the children that run the allocation checks.
# Lives next to segue-check-child, in the build tree and in the install tree (libexec/segue).
add_library(segue_alloc_counter SHARED alloc_counter.c)
set_target_properties(segue_alloc_counter PROPERTIES C_VISIBILITY_PRESET hidden)
segue_strict_warnings(segue_alloc_counter)
add_dependencies(segue-check-child segue_alloc_counter)

target_compile_definitions(segue_conformance PRIVATE
  SEGUE_CONFORMANCE_INSTALL_LIBEXECDIR="${CMAKE_INSTALL_LIBEXECDIR}"
  SEGUE_CHECK_CHILD_BUILD_PATH="${CMAKE_CURRENT_BINARY_DIR}/segue-check-child")
