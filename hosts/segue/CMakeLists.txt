# The `segue` command: main.cpp dispatches to the commands listed in commands.hpp, one
# cmd_<name>.cpp each (globbed, so a new command needs no change here).
file(GLOB segue_command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(segue main.cpp arguments.cpp exit_codes.cpp process_guard.cpp task_cli.cpp ${segue_command_sources})
target_link_libraries(segue PRIVATE segue::sdk fmt::fmt nlohmann_json::nlohmann_json)
segue_strict_warnings(segue)
# `segue check-plugin` runs each check in the helper segue-check-child (sdk/src/conformance).
add_dependencies(segue segue-check-child segue-skill-host)
