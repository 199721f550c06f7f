# An out-of-tree program embedding the installed SDK (tests/install/relocated_install.sh): built with
# find_package(segue) from the installed prefix only, it loads a task and its model and runs it.
cmake_minimum_required(VERSION 3.22)
project(segue_embed_check CXX)
find_package(segue 0.1 CONFIG REQUIRED)
# The package names its own prefix (not the prefix of a package it depends on).
foreach(path SEGUE_PLUGIN_DIR SEGUE_INCLUDE_DIR SEGUE_EXECUTABLE)
  if(NOT EXISTS "${${path}}")
    message(FATAL_ERROR "segueConfig.cmake: ${path} = ${${path}} does not exist")
  endif()
endforeach()
add_executable(embed_run main.cpp)
target_link_libraries(embed_run PRIVATE segue::sdk)
target_compile_features(embed_run PRIVATE cxx_std_20)
# Programs linked against the SDK search the install folder configured when the SDK was built; a
# moved prefix names its plugin folder (the package's SEGUE_PLUGIN_DIR) explicitly.
target_compile_definitions(embed_run PRIVATE EMBED_PLUGIN_DIR="${SEGUE_PLUGIN_DIR}")
