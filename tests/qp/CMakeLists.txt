# QP solver tests: oracles (enumeration, KKT residuals, finite differences) and the allocation count.
add_library(segue_qp_test_main OBJECT main.cpp)
target_link_libraries(segue_qp_test_main PUBLIC Catch2::Catch2)

add_executable(test_qp_solver test_solver.cpp $<TARGET_OBJECTS:segue_qp_test_main>)
target_link_libraries(test_qp_solver PRIVATE segue::qp Catch2::Catch2)
segue_strict_warnings(test_qp_solver)
catch_discover_tests(test_qp_solver TEST_PREFIX "qp: ")

# Separate executable: the heap counter interposes malloc/free and operator new/delete for the
# whole process.
add_executable(test_qp_allocations test_allocations.cpp $<TARGET_OBJECTS:segue_qp_test_main>)
target_link_libraries(test_qp_allocations PRIVATE segue::qp Catch2::Catch2)
segue_realtime_test(test_qp_allocations)
segue_strict_warnings(test_qp_allocations)
catch_discover_tests(test_qp_allocations TEST_PREFIX "qp alloc: ")
