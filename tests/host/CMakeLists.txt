# Host, ABI and bundled-plugin tests.
#
# Test libraries never go to the build tree's plugin directory (so `segue plugins` there stays
# clean): good test plugins land in test_plugins/, one library per rejection reason in rogue/.
set(test_plugin_dir ${CMAKE_CURRENT_BINARY_DIR}/test_plugins)
set(rogue_dir ${CMAKE_CURRENT_BINARY_DIR}/rogue)

# ---- The ABI headers compile, each on its own, as C11 and as C++20, warning-free ----
file(GLOB abi_headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/sdk/include/segue/abi/*.h
     ${PROJECT_SOURCE_DIR}/sdk/include/segue/abi/ext/*.h)
set(abi_c_sources)
set(abi_cxx_sources)
foreach(header ${abi_headers})
  file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR}/sdk/include/segue/abi ${header}) # e.g. ext/fit.h
  string(REGEX REPLACE "\\.h$" "" name ${rel})
  string(REPLACE "/" "_" name ${name})
  set(content "#include <segue/abi/${rel}>\ntypedef int segue_header_check_${name};\n")
  file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/abi_headers/${name}.c CONTENT "${content}")
  file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/abi_headers/${name}.cpp CONTENT "${content}")
  list(APPEND abi_c_sources ${CMAKE_CURRENT_BINARY_DIR}/abi_headers/${name}.c)
  list(APPEND abi_cxx_sources ${CMAKE_CURRENT_BINARY_DIR}/abi_headers/${name}.cpp)
endforeach()
add_library(test_abi_headers_c11 OBJECT ${abi_c_sources})
set_target_properties(test_abi_headers_c11 PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON
                      C_EXTENSIONS OFF)
add_library(test_abi_headers_cxx20 OBJECT ${abi_cxx_sources})
set_target_properties(test_abi_headers_cxx20 PROPERTIES CXX_STANDARD 20 CXX_EXTENSIONS OFF)
foreach(t test_abi_headers_c11 test_abi_headers_cxx20)
  target_link_libraries(${t} PRIVATE segue::abi)
  target_compile_options(${t} PRIVATE -Wall -Wextra -pedantic -Werror)
endforeach()
# Also as tests of their own, so the check shows in ctest (syntax only, a few ms each).
foreach(header ${abi_headers})
  file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR}/sdk/include/segue/abi ${header})
  string(REGEX REPLACE "\\.h$" "" name ${rel})
  string(REPLACE "/" "_" name ${name})
  add_test(NAME abi.${name}_h_compiles_as_c11
           COMMAND ${CMAKE_C_COMPILER} -std=c11 -Wall -Wextra -pedantic -Werror -fsyntax-only
                   -I${PROJECT_SOURCE_DIR}/sdk/include ${CMAKE_CURRENT_BINARY_DIR}/abi_headers/${name}.c)
  add_test(NAME abi.${name}_h_compiles_as_cxx20
           COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -Wall -Wextra -pedantic -Werror -fsyntax-only
                   -I${PROJECT_SOURCE_DIR}/sdk/include ${CMAKE_CURRENT_BINARY_DIR}/abi_headers/${name}.cpp)
endforeach()

# ---- Test libraries, in plain C against the ABI headers only ----
# segue_test_library(<target> <output dir> SOURCES ... [DEFINITIONS ...] [ALLOW_UNDEFINED])
function(segue_test_library target dir)
  cmake_parse_arguments(ARG "ALLOW_UNDEFINED" "" "SOURCES;DEFINITIONS" ${ARGN})
  add_library(${target} MODULE ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE segue::abi)
  target_compile_definitions(${target} PRIVATE ${ARG_DEFINITIONS})
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Werror)
  set_target_properties(${target} PROPERTIES PREFIX "lib" C_STANDARD 11 C_EXTENSIONS OFF
                        C_VISIBILITY_PRESET hidden LIBRARY_OUTPUT_DIRECTORY ${dir})
  if(NOT ARG_ALLOW_UNDEFINED)
    target_link_options(${target} PRIVATE -Wl,--no-undefined)
  endif()
endfunction()

set(tiny ${CMAKE_CURRENT_SOURCE_DIR}/plugins/tiny_skill.c)
segue_test_library(segue_test_c_spring ${test_plugin_dir} SOURCES plugins/c_spring.c)
segue_test_library(segue_test_old_minor ${test_plugin_dir} SOURCES ${tiny}
  DEFINITIONS TINY_OLD_MINOR TINY_ID="org.segue.test.old_minor")
segue_test_library(segue_test_new_minor ${test_plugin_dir} SOURCES ${tiny}
  DEFINITIONS TINY_NEW_MINOR TINY_ABI_MINOR=9 TINY_ID="org.segue.test.new_minor")
segue_test_library(segue_test_late_writer ${test_plugin_dir} SOURCES ${tiny}
  DEFINITIONS TINY_LATE_WRITER TINY_ID="org.segue.test.late_writer")

segue_test_library(segue_rogue_no_entry ${rogue_dir} SOURCES ${tiny}
  DEFINITIONS TINY_NO_ENTRY TINY_ID="org.segue.test.no_entry")
segue_test_library(segue_rogue_abi_major ${rogue_dir} SOURCES ${tiny}
  DEFINITIONS TINY_ABI_MAJOR=2 TINY_ID="org.segue.test.abi_major")
segue_test_library(segue_rogue_bad_descriptor ${rogue_dir} SOURCES ${tiny}
  DEFINITIONS TINY_BAD_DESCRIPTOR TINY_ID="org.segue.test.bad_descriptor")
segue_test_library(segue_rogue_dup_a ${rogue_dir} SOURCES ${tiny}
  DEFINITIONS TINY_ID="org.segue.test.duplicate")
segue_test_library(segue_rogue_dup_b ${rogue_dir} SOURCES ${tiny}
  DEFINITIONS TINY_ID="org.segue.test.duplicate")
segue_test_library(segue_rogue_undefined ${rogue_dir} SOURCES ${tiny} ALLOW_UNDEFINED
  DEFINITIONS TINY_UNDEFINED_SYMBOL TINY_ID="org.segue.test.undefined")
# A library whose dependency is not on the loader's path (no RPATH to it): the loader's own text.
add_library(segue_test_gone SHARED plugins/gone_dependency.c)
set_target_properties(segue_test_gone PROPERTIES LIBRARY_OUTPUT_DIRECTORY
                      ${CMAKE_CURRENT_BINARY_DIR}/gone)
segue_test_library(segue_rogue_gone_dependency ${rogue_dir} SOURCES ${tiny}
  DEFINITIONS TINY_GONE_DEPENDENCY TINY_ID="org.segue.test.gone_dependency")
target_link_libraries(segue_rogue_gone_dependency PRIVATE segue_test_gone)
set_target_properties(segue_rogue_gone_dependency PROPERTIES SKIP_BUILD_RPATH ON)
file(CONFIGURE OUTPUT ${rogue_dir}/libsegue_rogue_text.so
     CONTENT "This is a text file with a library's name: not a shared library.\n")
set(test_libraries segue_test_c_spring segue_test_old_minor segue_test_new_minor segue_test_late_writer
    segue_rogue_no_entry segue_rogue_abi_major segue_rogue_bad_descriptor segue_rogue_dup_a
    segue_rogue_dup_b segue_rogue_undefined segue_rogue_gone_dependency)

# ---- The host test program (Catch2) ----
add_executable(test_host test_main.cpp test_loading.cpp test_bundled.cpp test_config.cpp
                          test_policy.cpp test_in_process.cpp test_isolation.cpp)
target_link_libraries(test_host PRIVATE segue::host Catch2::Catch2 nlohmann_json::nlohmann_json
                                        segue_test_allocator)
# Exported so that its heap counter also serves the dlopen'ed plugins.
set_target_properties(test_host PROPERTIES ENABLE_EXPORTS ON)
target_compile_definitions(test_host PRIVATE
  SEGUE_TEST_PLUGIN_DIR="${test_plugin_dir}"
  SEGUE_TEST_ROGUE_DIR="${rogue_dir}"
  SEGUE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  SEGUE_TEST_SKILLS_DIR="${PROJECT_SOURCE_DIR}/samples/pick_and_place/skills"
  SEGUE_INSTALL_PLUGIN_DIR="${SEGUE_INSTALL_PLUGIN_DIR}"
  SEGUE_BUILD_PLUGIN_DIR="${SEGUE_BUILD_PLUGIN_DIR}")
segue_strict_warnings(test_host)
add_dependencies(test_host segue_gripper segue_ds_mlp segue_ds_linear segue-skill-host ${test_libraries})
catch_discover_tests(test_host TEST_PREFIX "host.")

# ---- The `segue plugins` command and the dispatcher ----
set(expect ${CMAKE_CURRENT_SOURCE_DIR}/expect_run.cmake)
function(segue_cli_test name)
  cmake_parse_arguments(ARG "" "CODE;STDOUT;STDERR;JSON_MIN_SKILLS" "ARGS;ENV" ${ARGN})
  string(REPLACE ";" "|" args "${ARG_ARGS}")
  add_test(NAME "cli.${name}"
           COMMAND ${CMAKE_COMMAND} -DCOMMAND=$<TARGET_FILE:segue> "-DARGS=${args}"
                   -DCODE=${ARG_CODE} "-DSTDOUT=${ARG_STDOUT}" "-DSTDERR=${ARG_STDERR}"
                   -DJSON_MIN_SKILLS=${ARG_JSON_MIN_SKILLS} -P ${expect})
  set_tests_properties("cli.${name}" PROPERTIES ENVIRONMENT "${ARG_ENV}")
endfunction()
segue_cli_test(plugins_lists_bundled_skills ARGS plugins CODE 0
  STDOUT "segue\\.ds_linear.*position.*segue\\.ds_mlp.*orientation.*segue\\.gripper.*joints"
  ENV "SEGUE_PLUGIN_PATH=")
segue_cli_test(plugins_reports_rejections_and_exits_0 ARGS plugins CODE 0
  STDOUT "segue\\.gripper.*Rejected libraries \\(7\\).*ABI major mismatch"
  ENV "SEGUE_PLUGIN_PATH=${rogue_dir}")
segue_cli_test(plugins_json ARGS plugins --json CODE 0 JSON_MIN_SKILLS 3
  STDOUT "\"rejected\"" ENV "SEGUE_PLUGIN_PATH=${rogue_dir}")
# Each skill's config schema, as the plugin declares it (docs/manifest.md points there).
segue_cli_test(plugins_json_config_schema ARGS plugins --json CODE 0
  STDOUT "\"config_schema\": [{]" ENV "SEGUE_PLUGIN_PATH=")
# --verbose: the search path, each library loaded or refused, on stderr (segue --help).
segue_cli_test(plugins_verbose ARGS plugins --verbose CODE 0
  STDERR "plugin search path: .*loaded segue\\.gripper .*refused .*search took"
  ENV "SEGUE_PLUGIN_PATH=${rogue_dir}")
segue_cli_test(plugins_extra_path ARGS plugins --path ${test_plugin_dir} CODE 0
  STDOUT "org\\.segue\\.test\\.c_spring.*point +euclidean +dim 3 +velocity" ENV "SEGUE_PLUGIN_PATH=")
segue_cli_test(help_lists_commands ARGS --help CODE 0 STDOUT "plugins")
segue_cli_test(help_command ARGS help plugins CODE 0 STDOUT "usage: segue plugins")
segue_cli_test(command_help_flag ARGS plugins --help CODE 0 STDOUT "usage: segue plugins")
segue_cli_test(unknown_command_suggests ARGS plugin CODE 2 STDERR "did you mean 'plugins'")
segue_cli_test(no_command ARGS "" CODE 2 STDERR "usage: segue")
segue_cli_test(plugins_bad_argument ARGS plugins --frobnicate CODE 2 STDERR "--frobnicate")
