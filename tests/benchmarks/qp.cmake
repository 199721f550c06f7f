# QP solver benchmarks (cold, warm, backward, floor); included by tests/benchmarks/CMakeLists.txt.
add_executable(bench_qp ${CMAKE_CURRENT_LIST_DIR}/bench_qp.cpp)
target_link_libraries(bench_qp PRIVATE segue::qp benchmark::benchmark)
segue_strict_warnings(bench_qp)
