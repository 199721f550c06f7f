# Run-time faults: a plugin that fails on purpose (error, NaN, overrun) is excluded by the executor,
# the rest of its group takes over, and `segue run` reports it and exits 3; with no skill left for a
# quantity the robot holds still. `segue bench` counts a skill's heap allocations (not under ASan,
# which owns malloc: SEGUE_SANITIZE tells the script).
segue_add_plugin(segue_test_faulty faulty_skill.cpp)
target_link_libraries(segue_test_faulty PRIVATE nlohmann_json::nlohmann_json)
# Not in the build tree's plugin folder: only the tests that ask for it load it.
set_target_properties(segue_test_faulty PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/plugins)

add_test(NAME "faults: a faulty skill is excluded and its group takes over"
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_faults.py $<TARGET_FILE:segue>
                 $<TARGET_FILE:segue_test_faulty> ${PROJECT_SOURCE_DIR}/samples/pick_and_place
                 ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties("faults: a faulty skill is excluded and its group takes over" PROPERTIES
                     ENVIRONMENT "SEGUE_SANITIZE=$<BOOL:${SEGUE_SANITIZE}>")
