# Tests of the task layer (segue::task) and of the `segue` command's task commands.
#
# C++ unit tests: compose(), the JSON and CSV readers, the atomic writer and segue::files, the
# checks, the table of check types against the schema and docs, the per-step displacements. CLI tests: cli_test.py runs
# the real `segue` binary on mutated copies of the pick-and-place sample, one ctest test per case.
# Tests labelled "bug" document a known defect and fail until it is fixed; "slow" ones train the
# sample's full models (still run by default).
add_executable(test_task test_main.cpp test_compose.cpp test_json_csv.cpp test_checks.cpp
                         test_checks_motion.cpp test_check_table.cpp test_variables.cpp test_simulation_section.cpp
                         test_config_file.cpp test_config_files.cpp test_weight_settings.cpp
                         test_controller.cpp test_checks_setup.cpp test_files.cpp test_recording.cpp)
target_link_libraries(test_task PRIVATE segue::task Catch2::Catch2)
# test_check_table.cpp reads docs/ and the sources of the source tree.
target_compile_definitions(test_task PRIVATE SEGUE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# test_variables.cpp creates bundled skills (segue.gripper) from the build tree's plugin folder.
# test_controller.cpp runs the pick-and-place sample (segue.ds_mlp and segue.gripper).
add_dependencies(test_task segue_gripper segue_ds_mlp)
segue_strict_warnings(test_task)
catch_discover_tests(test_task TEST_PREFIX "task: " TEST_SPEC "~[bug]" PROPERTIES LABELS "task")
# segue::Controller's real-time path: a binary of its own, the tests' heap counter interposes
# malloc and operator new for the whole process (segue_realtime_test).
add_executable(test_controller_realtime test_main.cpp test_controller_realtime.cpp)
target_link_libraries(test_controller_realtime PRIVATE segue::task Catch2::Catch2)
target_compile_definitions(test_controller_realtime PRIVATE SEGUE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_controller_realtime segue_gripper segue_ds_mlp)
segue_realtime_test(test_controller_realtime)
segue_strict_warnings(test_controller_realtime)
catch_discover_tests(test_controller_realtime TEST_PREFIX "task realtime: "
                     PROPERTIES LABELS "task;realtime")
# The unit tests tagged [bug] document known defects and fail until they are fixed.
add_test(NAME "task: known bugs (unit tests tagged [bug])" COMMAND test_task "[bug]")
set_tests_properties("task: known bugs (unit tests tagged [bug])" PROPERTIES LABELS "task;bug")

find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(STATUS "tests/task: no python3, the segue CLI tests are skipped")
  return()
endif()

set(task_cli_cases
  demo_missing_column demo_nan demo_too_few_rows demo_non_monotonic_phase
  model_other_weight_type model_renamed_skill model_other_plugin model_not_a_model
  unknown_plugin binding_to_undeclared_quantity channel_dimension_mismatch channel_geometry_mismatch
  unknown_channel malformed_json unknown_manifest_key wrong_typed_field missing_required_field
  robot_file_error q0_size relative_paths_resolve_against_manifest_folder
  plugin_nan_at_run_time train_is_deterministic model_portable_to_student json_outputs
  checks_in_another_setup
  generate_reproduces_sample
  non_utf8_folder broken_pipe steps_beyond_memory dt_beyond_a_control_period
  variables_type_error_names_the_file demo_line_ends_and_signs messages_name_the_fix
  fitted_skills_one_seed bounds_errors_name_the_field)
# Known defects: each case fails until its bug is fixed (see the docstring of the case).
set(task_cli_bug_cases
  demo_line_numbers_after_blank_line model_other_weight_type_names_the_type plugin_throw_at_run_time
  bind_pointer_is_escaped)
set(task_cli_slow_cases e2e_teacher_diagonal e2e_teacher_full e2e_generated e2e_teacher_fitted)

set(rogue_dir ${CMAKE_BINARY_DIR}/tests/conformance/rogues/lib)
foreach(case ${task_cli_cases} ${task_cli_bug_cases} ${task_cli_slow_cases})
  add_test(NAME "task cli: ${case}"
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.py
                   --segue $<TARGET_FILE:segue> --samples ${PROJECT_SOURCE_DIR}/samples/pick_and_place
                   --rogues ${rogue_dir} --work ${CMAKE_CURRENT_BINARY_DIR}/cli_work ${case})
  set(labels task cli)
  if(case IN_LIST task_cli_bug_cases)
    list(APPEND labels bug)
  endif()
  if(case IN_LIST task_cli_slow_cases)
    list(APPEND labels slow)
    set_tests_properties("task cli: ${case}" PROPERTIES TIMEOUT 300)
  else()
    set_tests_properties("task cli: ${case}" PROPERTIES TIMEOUT 60)
  endif()
  set_tests_properties("task cli: ${case}" PROPERTIES LABELS "${labels}")
endforeach()
# 220 000 bench steps: about 3 s in Release, half a minute under ASan.
set_tests_properties("task cli: steps_beyond_memory" PROPERTIES TIMEOUT 180)
# The rogue plugins come from tests/conformance; without them those cases cannot run.
foreach(case plugin_nan_at_run_time plugin_throw_at_run_time)
  if(NOT TARGET rogue_none OR NOT TARGET rogue_nan OR NOT TARGET rogue_throw)
    set_tests_properties("task cli: ${case}" PROPERTIES DISABLED TRUE)
  endif()
endforeach()

# samples/pick_and_place: data/segments/ and skills/{pick,place}_ds_diffeo.json are segue fit's output
# (fit_skills.sh); refitting them from the demonstrations gives the committed files byte for byte.
add_test(NAME "sample pick_and_place: segue fit reproduces the fitted skills"
         COMMAND bash ${PROJECT_SOURCE_DIR}/samples/pick_and_place/fit_skills.sh $<TARGET_FILE:segue>
                 ${CMAKE_CURRENT_BINARY_DIR}/pick_and_place_refit)
set_tests_properties("sample pick_and_place: segue fit reproduces the fitted skills"
                     PROPERTIES LABELS "sample;regenerate" TIMEOUT 120
                                ENVIRONMENT "PYTHON=${Python3_EXECUTABLE}")
