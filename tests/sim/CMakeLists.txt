# The simulation host (label sim, not in the ASan job: .ci/sanitize): the MJCF generator against the
# forward kinematics, a one-seed pick-and-place run in MuJoCo, bad input.
if(NOT SEGUE_BUILD_SIM)
  return()
endif()
add_executable(test_sim_mjcf test_mjcf.cpp)
target_link_libraries(test_sim_mjcf PRIVATE segue_sim_core Catch2::Catch2)
target_compile_definitions(test_sim_mjcf PRIVATE SEGUE_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples")
segue_strict_warnings(test_sim_mjcf)
catch_discover_tests(test_sim_mjcf TEST_PREFIX "sim mjcf: " PROPERTIES LABELS sim)

foreach(case pick_and_place_one_seed mjcf_does_not_compile overlapping_bodies out_of_reach
             timestep_not_divisor unknown_key friction_above_one unstable push_unknown_body
             pushed_wrist_recovers frames frames_no_display
             sweeping_one_seed tool_unknown_frame region_bad_input)
  add_test(NAME "sim: ${case}"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sim_test.sh $<TARGET_FILE:segue> $<TARGET_FILE:segue-sim>
                   ${PROJECT_SOURCE_DIR}/samples ${CMAKE_CURRENT_BINARY_DIR}/work ${case})
  set_tests_properties("sim: ${case}" PROPERTIES LABELS "sim;cli" TIMEOUT 300)
endforeach()
# Two `xvfb-run -a` started at once may pick the same display number: one at a time.
set_tests_properties("sim: frames" PROPERTIES RESOURCE_LOCK xvfb)

# One frame rendered offscreen with MuJoCo's segmentation rendering, under a virtual X server
# (xvfb-run, Debian's xvfb): the robot's geoms and the box inside their projected bounding boxes.
find_package(ZLIB REQUIRED)
add_executable(test_sim_render test_render.cpp)
target_link_libraries(test_sim_render PRIVATE segue_sim_core Catch2::Catch2 ZLIB::ZLIB)
target_compile_definitions(test_sim_render PRIVATE SEGUE_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples")
segue_strict_warnings(test_sim_render)
add_test(NAME "sim: render segmentation" COMMAND xvfb-run -a $<TARGET_FILE:test_sim_render>)
set_tests_properties("sim: render segmentation" PROPERTIES LABELS sim TIMEOUT 120 RESOURCE_LOCK xvfb)
