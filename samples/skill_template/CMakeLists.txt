# A Segue skill plugin, built against an installed SDK. Copy this folder, rename the project, the
# target and the skill id, and build:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<segue install prefix>
#   cmake --build build
#   <prefix>/bin/segue check-plugin build/libreach_skill.so
# Walk-through: docs/writing-a-skill.md in the Segue repository.
cmake_minimum_required(VERSION 3.22)
project(reach_skill VERSION 1.0.0 LANGUAGES CXX)

find_package(segue 0.1 CONFIG REQUIRED)          # segue::abi, segue_add_skill_plugin()
find_package(nlohmann_json 3.11 REQUIRED)        # for segue/plugin/config.hpp

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

segue_add_skill_plugin(reach_skill src/reach_skill.cpp)
target_link_libraries(reach_skill PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(reach_skill PRIVATE -Wall -Wextra -Wpedantic)

# `ctest` in the build folder runs the conformance suite on the plugin.
enable_testing()
add_test(NAME conformance COMMAND ${SEGUE_EXECUTABLE} check-plugin $<TARGET_FILE:reach_skill>)
