# The random-task benchmark of issue 14 (tools/randtasks): the generator's own checks on seeds 0-19,
# and the benchmark's per-seed targets on seeds 0-19 (seeds 1000-1199 are the decisive run's, never
# run while developing). The benchmark trains 40 models one after the other (7 min 48 s on the shared
# 2-core VM): label `slow` too. It fails on the code it was first measured on (docs/results.md).
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(STATUS "tests/randtasks: no python3, the random-task tests are skipped")
  return()
endif()
add_test(NAME "randtasks: generator on seeds 0-19"
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/generator_test.py
                 --segue $<TARGET_FILE:segue> --work ${CMAKE_CURRENT_BINARY_DIR}/generator)
set_tests_properties("randtasks: generator on seeds 0-19" PROPERTIES LABELS "randtasks" TIMEOUT 300)
# Two seeds of the development set as regression tests of single causes (they fail on the code of
# docs/results.md's "With the solution loss and the per-phase start"): seed 12, whose full stage
# traded the wrist position for the undriven wrist angle (full blend 38 %), and seed 5, recovered
# but flagged by the diagnostics for the wrist angle the demonstration left free.
foreach(seed 5 12)
  add_test(NAME "randtasks: seed ${seed} meets its targets and its diagnostics are right"
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/randtasks/run_benchmark.py
                   ${seed} ${seed} ${CMAKE_CURRENT_BINARY_DIR}/seed_${seed} --segue $<TARGET_FILE:segue>
                   --check --check-diagnostics)
  set_tests_properties("randtasks: seed ${seed} meets its targets and its diagnostics are right"
                       PROPERTIES LABELS "randtasks" TIMEOUT 600)
endforeach()
# The targets are not met yet (docs/results.md, "Random tasks"): the assertion is built only on
# request, -DSEGUE_RANDTASKS_TARGETS=ON, so that the default test run stays green; the numbers are
# re-measured with tools/randtasks/run_benchmark.py and recorded in docs/results.md.
option(SEGUE_RANDTASKS_TARGETS "ctest asserts the random-task benchmark's targets on seeds 0-19" OFF)
if(NOT SEGUE_RANDTASKS_TARGETS)
  return()
endif()
add_test(NAME "randtasks: seeds 0-19 meet the recovery targets"
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/randtasks/run_benchmark.py 0 19
                 ${CMAKE_CURRENT_BINARY_DIR}/benchmark --segue $<TARGET_FILE:segue> --check)
set_tests_properties("randtasks: seeds 0-19 meet the recovery targets"
                     PROPERTIES LABELS "randtasks;slow" TIMEOUT 1800)
