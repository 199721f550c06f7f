# libFuzzer targets for the parsers of user files: the task manifest, the demonstration CSV, the
# model file and a variables file substituted into a task (docs/robustness.md). Built only with
# -DSEGUE_BUILD_FUZZERS=ON and clang; .ci/fuzz configures build-fuzz that way, builds only these
# targets and runs each on tests/fuzz/corpus/.
if(NOT SEGUE_BUILD_FUZZERS)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "SEGUE_BUILD_FUZZERS needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()

set(segue_fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
                     -fno-omit-frame-pointer -g)
# The SDK libraries the parsers live in get coverage instrumentation and the sanitizers; the
# plugins stay uninstrumented (they link with --no-undefined, which clang's sanitized shared
# libraries cannot satisfy).
foreach(module geometry qp compose robot host conformance weights train exec task)
  if(TARGET segue_${module})
    get_target_property(type segue_${module} TYPE)
    if(NOT type STREQUAL "INTERFACE_LIBRARY")
      target_compile_options(segue_${module} PRIVATE -fsanitize=fuzzer-no-link,address,undefined
                             -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
    endif()
  endif()
endforeach()

foreach(parser manifest csv model variables)
  add_executable(fuzz_${parser} fuzz_${parser}.cpp)
  target_link_libraries(fuzz_${parser} PRIVATE segue::task)
  target_compile_options(fuzz_${parser} PRIVATE ${segue_fuzz_flags})
  target_link_options(fuzz_${parser} PRIVATE ${segue_fuzz_flags})
  target_compile_definitions(fuzz_${parser} PRIVATE
    SEGUE_FUZZ_SAMPLE_DIR="${PROJECT_SOURCE_DIR}/samples/pick_and_place"
    SEGUE_FUZZ_POURING_DIR="${PROJECT_SOURCE_DIR}/samples/pouring"
    SEGUE_FUZZ_PLUGIN_DIR="${SEGUE_BUILD_PLUGIN_DIR}")
  segue_strict_warnings(fuzz_${parser})
endforeach()
# The model target loads the teacher task: it needs the bundled plugins of the sample.
add_dependencies(fuzz_model segue_ds_mlp segue_gripper)
add_dependencies(fuzz_variables segue_ds_linear segue_gripper)
add_custom_target(segue_fuzzers DEPENDS fuzz_manifest fuzz_csv fuzz_model fuzz_variables)
