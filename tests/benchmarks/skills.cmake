# evaluate() of every bundled skill with a 3-D output (the learned ones fitted on a generated
# family) through the ABI.
add_executable(bench_skills ${CMAKE_CURRENT_LIST_DIR}/bench_skills.cpp)
target_include_directories(bench_skills PRIVATE ${PROJECT_SOURCE_DIR}/tests/skills)
target_link_libraries(bench_skills PRIVATE segue::host nlohmann_json::nlohmann_json
                      benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(bench_skills PRIVATE SEGUE_BUILD_PLUGIN_DIR="${SEGUE_BUILD_PLUGIN_DIR}")
segue_strict_warnings(bench_skills)
add_dependencies(bench_skills segue_ds_diffeo segue_ds_lpv segue_vmp segue_dmp segue_ds_linear segue_gripper)
