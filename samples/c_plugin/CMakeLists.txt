# A Segue skill plugin in plain C11, built against the ABI-only part of an installed SDK: no C++
# compiler, no Eigen, Boost, fmt, nlohmann_json, urdfdom or KDL. Copy this folder, rename the
# project, the target and the skill id, and build:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<segue install prefix>
#   cmake --build build
#   <prefix>/bin/segue check-plugin build/libc_reach.so
# Without CMake (pkg-config): see README.md.
cmake_minimum_required(VERSION 3.22)
project(c_reach VERSION 1.0.0 LANGUAGES C)

find_package(segue 0.1 CONFIG REQUIRED COMPONENTS abi)   # segue::abi, segue_add_skill_plugin()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

segue_add_skill_plugin(c_reach src/c_reach.c)
target_compile_options(c_reach PRIVATE -Wall -Wextra -Wpedantic)

# `ctest` in the build folder runs the conformance suite on the plugin.
enable_testing()
add_test(NAME conformance COMMAND ${SEGUE_EXECUTABLE} check-plugin $<TARGET_FILE:c_reach>)
