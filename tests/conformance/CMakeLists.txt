# Conformance: the rogues' gallery against `segue check-plugin`'s suite, the bundled plugins
# against every check, and the plugin author's path (install + find_package + template).
add_subdirectory(rogues)

add_executable(test_conformance test_main.cpp test_rogues.cpp test_bundled.cpp test_elf.cpp)
target_link_libraries(test_conformance PRIVATE segue::conformance Catch2::Catch2)
target_compile_definitions(test_conformance PRIVATE
  SEGUE_ROGUE_DIR="${SEGUE_ROGUE_DIR}"
  SEGUE_TEST_PLUGIN_DIR="${SEGUE_BUILD_PLUGIN_DIR}"
  SEGUE_TEST_CHECK_CHILD="$<TARGET_FILE:segue-check-child>")
add_dependencies(test_conformance segue-check-child ${SEGUE_ROGUE_TARGETS})
segue_strict_warnings(test_conformance)
catch_discover_tests(test_conformance TEST_PREFIX "conformance: ")

# CI: install the SDK to a temporary prefix, build samples/skill_template against it, check it and
# load it. Needs the whole project built (the install step installs every target).
add_test(NAME "conformance: author's path (install, find_package, template, check-plugin)"
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/authors_path.sh ${CMAKE_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR}/samples/skill_template)
