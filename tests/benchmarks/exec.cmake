# One control step of the executor (skills + weights + QP) on the paper's robots.
add_executable(bench_exec ${CMAKE_CURRENT_LIST_DIR}/bench_exec.cpp)
target_include_directories(bench_exec PRIVATE ${CMAKE_CURRENT_LIST_DIR}/../exec)
target_link_libraries(bench_exec PRIVATE segue::exec benchmark::benchmark benchmark::benchmark_main)
segue_strict_warnings(bench_exec)
