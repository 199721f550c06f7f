# URDF robots: the shipped WAM and Atlas against an independent forward kinematics, Jacobians against
# finite differences through log_map, limits, JSON errors, and the allocation count of a kinematics step.
add_library(segue_robot_test_main OBJECT main.cpp)
target_link_libraries(segue_robot_test_main PUBLIC Catch2::Catch2)

add_executable(test_urdf_chain test_urdf_chain.cpp $<TARGET_OBJECTS:segue_robot_test_main>)
target_link_libraries(test_urdf_chain PRIVATE segue::robot nlohmann_json::nlohmann_json Catch2::Catch2)
target_compile_definitions(test_urdf_chain PRIVATE
  SEGUE_ROBOTS_DIR="${PROJECT_SOURCE_DIR}/samples/robots" SEGUE_TEST_SCRATCH="${CMAKE_CURRENT_BINARY_DIR}")
segue_strict_warnings(test_urdf_chain)
catch_discover_tests(test_urdf_chain TEST_PREFIX "urdf: ")

# Separate executable: it interposes malloc/free and operator new/delete for the whole process.
add_executable(test_urdf_allocations test_urdf_allocations.cpp $<TARGET_OBJECTS:segue_robot_test_main>)
target_link_libraries(test_urdf_allocations PRIVATE segue::robot Catch2::Catch2)
segue_realtime_test(test_urdf_allocations)
target_compile_definitions(test_urdf_allocations PRIVATE
  SEGUE_ROBOTS_DIR="${PROJECT_SOURCE_DIR}/samples/robots")
segue_strict_warnings(test_urdf_allocations)
catch_discover_tests(test_urdf_allocations TEST_PREFIX "urdf alloc: ")

# Inverse kinematics: random poses recovered on the WAM and planar chains, limits, unreachable targets.
add_executable(test_inverse_kinematics test_inverse_kinematics.cpp $<TARGET_OBJECTS:segue_robot_test_main>)
target_link_libraries(test_inverse_kinematics PRIVATE segue::robot Catch2::Catch2)
target_compile_definitions(test_inverse_kinematics PRIVATE
  SEGUE_ROBOTS_DIR="${PROJECT_SOURCE_DIR}/samples/robots")
segue_strict_warnings(test_inverse_kinematics)
catch_discover_tests(test_inverse_kinematics TEST_PREFIX "ik: ")
