# A control loop embedding Segue (segue::Controller, docs/embedding.md), built against an installed
# SDK. Copy this folder and build:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<segue install prefix>
#   cmake --build build
#   build/control_loop MANIFEST MODEL      (README.md)
cmake_minimum_required(VERSION 3.22)
project(segue_control_loop VERSION 1.0.0 LANGUAGES CXX)

find_package(segue 0.1 CONFIG REQUIRED) # segue::sdk

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

add_executable(control_loop main.cpp)
target_link_libraries(control_loop PRIVATE segue::sdk)
target_compile_features(control_loop PRIVATE cxx_std_20)
target_compile_options(control_loop PRIVATE -Wall -Wextra -Wpedantic)
# The installed package's plugin folder, the default of --plugin-path: the bundled skills.
target_compile_definitions(control_loop PRIVATE SEGUE_SAMPLE_PLUGIN_DIR="${SEGUE_PLUGIN_DIR}")
