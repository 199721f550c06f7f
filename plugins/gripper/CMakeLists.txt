segue_add_plugin(segue_gripper gripper.cpp)
target_link_libraries(segue_gripper PRIVATE nlohmann_json::nlohmann_json)
