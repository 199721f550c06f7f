# Benchmarks of segue::weights and segue::train.
add_executable(bench_train ${CMAKE_CURRENT_LIST_DIR}/bench_train.cpp)
target_include_directories(bench_train PRIVATE ${PROJECT_SOURCE_DIR}/tests/learn)
target_link_libraries(bench_train PRIVATE segue::train segue::weights benchmark::benchmark)
segue_strict_warnings(bench_train)
