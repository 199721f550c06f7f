# What process isolation of a skill costs per control step (docs/performance.md, "Isolated skills").
add_executable(bench_isolation ${CMAKE_CURRENT_LIST_DIR}/bench_isolation.cpp)
target_link_libraries(bench_isolation PRIVATE segue::host)
target_compile_definitions(bench_isolation PRIVATE SEGUE_BUILD_PLUGIN_DIR="${SEGUE_BUILD_PLUGIN_DIR}"
                           SEGUE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
segue_strict_warnings(bench_isolation)
add_dependencies(bench_isolation segue_ds_mlp segue-skill-host)
