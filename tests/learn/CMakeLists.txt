# Tests of segue::weights and segue::train (weight models, Adam, the KKT-loss trainer).
add_executable(test_learn test_main.cpp test_mlp.cpp test_weights.cpp test_train.cpp test_names.cpp)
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
