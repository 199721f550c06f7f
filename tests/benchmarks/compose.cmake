# The many-skills task: compose() and the real `segue validate` for N = 250 … 2000 skills, with the
# time(N)/time(N/2) ratios (docs/robustness.md "Many skills").
add_executable(bench_compose ${CMAKE_CURRENT_LIST_DIR}/bench_compose.cpp)
target_link_libraries(bench_compose PRIVATE segue::compose benchmark::benchmark)
target_compile_definitions(bench_compose PRIVATE SEGUE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           SEGUE_BINARY="$<TARGET_FILE:segue>" SEGUE_BENCH_WORK="${CMAKE_CURRENT_BINARY_DIR}")
add_dependencies(bench_compose segue segue_gripper segue_ds_mlp)
segue_strict_warnings(bench_compose)
