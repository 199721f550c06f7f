# `segue demo` (demonstrations from joint recordings, docs/demonstrations.md) through the real
# binary: demo_test.py, one ctest test per case, label "demo". Needs Debian's python3 with numpy.
find_program(SEGUE_TEST_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT SEGUE_TEST_PYTHON3)
  find_program(SEGUE_TEST_PYTHON3 NAMES python3 REQUIRED)
endif()

set(demo_cases
  roundtrip_pick_and_place roundtrip_pouring run_trajectory_as_recording quaternion_sign_continuity gaps_and_jitter_reported
  resampling lowpass_sinusoid lowpass_step bad_arguments joint_limit_warning)
foreach(case ${demo_cases})
  add_test(NAME "demo: ${case}"
           COMMAND ${SEGUE_TEST_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/demo_test.py
                   --segue $<TARGET_FILE:segue> --source-dir ${PROJECT_SOURCE_DIR}
                   --work ${CMAKE_CURRENT_BINARY_DIR}/work ${case})
  set_tests_properties("demo: ${case}" PROPERTIES LABELS "demo;cli" TIMEOUT 120)
endforeach()
