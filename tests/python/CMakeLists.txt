# The Python package's tests (pytest, Debian's python3-pytest), label "python": one ctest test per
# file, each with PYTHONPATH=<build>/python. Not in the sanitizer job (.ci/sanitize builds without
# the package: an interpreter cannot load an ASan-instrumented module).
if(NOT SEGUE_BUILD_PYTHON)
  return()
endif()
set(segue_python_env
  PYTHONPATH=${CMAKE_BINARY_DIR}/python
  SEGUE_SOURCE_DIR=${PROJECT_SOURCE_DIR}
  SEGUE_CLI=$<TARGET_FILE:segue>
  PYTHONDONTWRITEBYTECODE=1
  MPLBACKEND=Agg)
foreach(case api python_skill cli_identical)
  add_test(NAME "python: ${case}"
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
            --basetemp=${CMAKE_CURRENT_BINARY_DIR}/tmp_${case}
            ${CMAKE_CURRENT_SOURCE_DIR}/test_${case}.py
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties("python: ${case}" PROPERTIES LABELS "python" TIMEOUT 600
                       ENVIRONMENT "${segue_python_env}")
endforeach()
# The example of docs/python.md, end to end (train, run, plot, controller loop).
add_test(NAME "python: sample pick_and_place.py"
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/samples/python/pick_and_place.py
          ${CMAKE_CURRENT_BINARY_DIR}/sample_out)
# The step benchmark in its quick form: it runs and prints its table (no speed asserted here; the
# numbers are in docs/performance.md).
add_test(NAME "python: bench_controller --quick"
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/bench_controller.py --quick)
set_tests_properties("python: sample pick_and_place.py" "python: bench_controller --quick"
                     PROPERTIES LABELS "python" TIMEOUT 600 ENVIRONMENT "${segue_python_env}")
