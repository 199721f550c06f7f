# Robot models and the executor: kinematics against finite differences, closed-loop runs of in-process
# skills, safety faults, and the allocation count of a control step.
add_library(segue_exec_test_main OBJECT main.cpp)
target_link_libraries(segue_exec_test_main PUBLIC Catch2::Catch2)

add_executable(test_robot test_robot.cpp $<TARGET_OBJECTS:segue_exec_test_main>)
target_link_libraries(test_robot PRIVATE segue::robot nlohmann_json::nlohmann_json Catch2::Catch2)
segue_strict_warnings(test_robot)
catch_discover_tests(test_robot TEST_PREFIX "robot: ")

add_executable(test_executor test_executor.cpp test_sequential_weights.cpp
                             $<TARGET_OBJECTS:segue_exec_test_main>)
target_link_libraries(test_executor PRIVATE segue::exec Catch2::Catch2)
segue_strict_warnings(test_executor)
catch_discover_tests(test_executor TEST_PREFIX "exec: ")

# Separate executable: it interposes malloc/free and operator new/delete for the whole process.
add_executable(test_exec_allocations test_allocations.cpp $<TARGET_OBJECTS:segue_exec_test_main>)
target_link_libraries(test_exec_allocations PRIVATE segue::exec Catch2::Catch2)
segue_realtime_test(test_exec_allocations)
segue_strict_warnings(test_exec_allocations)
catch_discover_tests(test_exec_allocations TEST_PREFIX "exec alloc: ")
