cmake_minimum_required(VERSION 3.22)
project(segue VERSION 0.1.0 DESCRIPTION "Sequence and blend robot skills via differentiable optimization"
        LANGUAGES C CXX)

option(SEGUE_BUILD_TESTS "Build the test suite" ON)
option(SEGUE_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(SEGUE_NATIVE "Compile with -march=native (benchmarks only; off by default, see docs/architecture.md)" OFF)
option(SEGUE_SANITIZE "Set by .ci/sanitize: this build has ASan+UBSan (for tests that cannot run under ASan)" OFF)
option(SEGUE_BUILD_FUZZERS "Build the libFuzzer targets of tests/fuzz (needs clang; .ci/fuzz)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(SegueTargets)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(Threads REQUIRED)
# The simulation host (hosts/segue-sim, docs/simulation.md): MuJoCo (Debian: libmujoco-dev).
find_package(mujoco QUIET)
option(SEGUE_BUILD_SIM "Build the MuJoCo simulation host segue-sim" ${mujoco_FOUND})
if(SEGUE_BUILD_SIM AND NOT mujoco_FOUND)
  message(FATAL_ERROR "SEGUE_BUILD_SIM is ON but MuJoCo was not found (Debian: libmujoco-dev)")
endif()
if(SEGUE_BUILD_SIM)
  # Debian 12's mujoco::mujoco names /usr/include/libqhull_r/, which only libqhull-dev installs and
  # MuJoCo's public headers do not need: keep the include folders that exist.
  get_target_property(mujoco_includes mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
  set(mujoco_existing_includes)
  foreach(dir IN LISTS mujoco_includes)
    if(EXISTS "${dir}")
      list(APPEND mujoco_existing_includes "${dir}")
    endif()
  endforeach()
  set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${mujoco_existing_includes}")
endif()
# Eigen's switch for "no heap allocation here" (Eigen::internal::set_is_malloc_allowed), used by the
# real-time tests. Defined for every target of the build, and exported with the SDK libraries
# (SegueTargets.cmake), so that every translation unit sees the same Eigen; without assertions
# (NDEBUG) it costs nothing.
add_compile_definitions(EIGEN_RUNTIME_NO_MALLOC)

# Where the host looks for plugins after SEGUE_PLUGIN_PATH: the install directory, then the build tree.
set(SEGUE_INSTALL_PLUGIN_DIR ${CMAKE_INSTALL_FULL_LIBDIR}/segue/plugins)
set(SEGUE_BUILD_PLUGIN_DIR ${CMAKE_BINARY_DIR}/plugins)

add_subdirectory(sdk)
add_subdirectory(plugins)
add_subdirectory(hosts)

# The Python package (python/, docs/python.md): on by default when Debian's Python 3 (with NumPy)
# and pybind11 are found; not in the sanitizer build (an interpreter cannot load an ASan module).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python 3 of the Python package")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
find_package(pybind11 CONFIG QUIET)
set(segue_python_default OFF)
if(Python3_FOUND AND pybind11_FOUND AND NOT SEGUE_SANITIZE)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy" RESULT_VARIABLE segue_no_numpy
                  OUTPUT_QUIET ERROR_QUIET)
  if(segue_no_numpy EQUAL 0)
    set(segue_python_default ON)
  endif()
endif()
option(SEGUE_BUILD_PYTHON "Build the Python package (python/)" ${segue_python_default})
if(SEGUE_BUILD_PYTHON)
  if(NOT Python3_FOUND OR NOT pybind11_FOUND)
    message(FATAL_ERROR "SEGUE_BUILD_PYTHON needs Python 3 with its development files and pybind11 "
                        "(Debian: python3-dev pybind11-dev python3-numpy)")
  endif()
  add_subdirectory(python)
endif()

if(SEGUE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# Samples that build a tool or register tests (samples/sweeping: the demonstration generator;
# samples/pouring: the tests of its generator and of its targets).
add_subdirectory(samples/sweeping)
add_subdirectory(samples/pouring)
include(SegueInstall)
