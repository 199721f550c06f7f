# Tests of segue::weights and segue::train (weight models, Adam, the KKT-loss trainer).
add_executable(test_learn test_main.cpp test_mlp.cpp test_weights.cpp test_train.cpp test_names.cpp
                          test_bounds.cpp)
target_link_libraries(test_learn PRIVATE segue::train segue::weights Catch2::Catch2)
target_compile_definitions(test_learn PRIVATE SEGUE_LEARN_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
segue_strict_warnings(test_learn)
catch_discover_tests(test_learn)

# Separate binary: the tests' heap counter interposes malloc and operator new for the whole
# process (segue_realtime_test); under ASan it counts through the sanitizer's hooks instead.
add_executable(test_learn_realtime test_main.cpp test_realtime.cpp)
target_link_libraries(test_learn_realtime PRIVATE segue::weights Catch2::Catch2)
segue_realtime_test(test_learn_realtime)
segue_strict_warnings(test_learn_realtime)
catch_discover_tests(test_learn_realtime)

# A distractor that drives part of its group's quantities (org.segue.test.orbit, plain C against the
# ABI only), and the end-to-end check that it does not capture the weight. In its own folder so the
# host's plugin search never sees it unless a test asks.
add_library(segue_test_orbit MODULE plugins/orbit.c)
target_link_libraries(segue_test_orbit PRIVATE segue::abi)
target_compile_options(segue_test_orbit PRIVATE -Wall -Wextra -Wpedantic -Werror)
set_target_properties(segue_test_orbit PROPERTIES PREFIX "lib" C_STANDARD 11 C_EXTENSIONS OFF
                      C_VISIBILITY_PRESET hidden
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/orbit_plugin)
target_link_options(segue_test_orbit PRIVATE -Wl,--no-undefined)
add_test(NAME learn.partial_skill_does_not_capture_weight
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/partial_skill.sh $<TARGET_FILE:segue>
                 ${PROJECT_SOURCE_DIR}/samples/pick_and_place ${CMAKE_CURRENT_BINARY_DIR}/orbit_plugin)
set_tests_properties(learn.partial_skill_does_not_capture_weight PROPERTIES LABELS "learn;cli")

# A hand-over late in the phase (close at 0.30, open at 0.85) learnt with the default settings on
# seeds 0-2: the per-phase initialisation; a random start kept w_close = 1 to the end.
add_test(NAME learn.late_handover_is_learnt
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/late_handover.py $<TARGET_FILE:segue>
                 ${CMAKE_CURRENT_BINARY_DIR}/late_handover)
set_tests_properties(learn.late_handover_is_learnt PROPERTIES LABELS "learn;cli")

# The floor sample on one seed (samples/pick_and_place/floor.sh; the 5-seed table is in
# docs/results.md): trained through the bounded QP it follows the floor, trained without the bound
# its path along the floor is worse by more than the (here zero) seed spread; the floor holds.
add_test(NAME learn.floor_bound_earns_its_place
         COMMAND bash -c "SEEDS=0 CHECK=1 SEGUE='$<TARGET_FILE:segue>' bash '${PROJECT_SOURCE_DIR}/samples/pick_and_place/floor.sh' '${CMAKE_CURRENT_BINARY_DIR}/floor'")
set_tests_properties(learn.floor_bound_earns_its_place PROPERTIES LABELS "learn;cli;sample" TIMEOUT 300)
