# The `segue` command's own units (hosts/segue), compiled in directly: the exit codes of faults and
# errors, the command-line parser.
set(segue_cli_dir ${PROJECT_SOURCE_DIR}/hosts/segue)
add_executable(test_cli test_exit_codes.cpp test_arguments.cpp ${segue_cli_dir}/exit_codes.cpp
                        ${segue_cli_dir}/arguments.cpp)
target_include_directories(test_cli PRIVATE ${segue_cli_dir})
target_link_libraries(test_cli PRIVATE segue::sdk fmt::fmt Catch2::Catch2)
segue_strict_warnings(test_cli)
catch_discover_tests(test_cli TEST_PREFIX "cli: ")
