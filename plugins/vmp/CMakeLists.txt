segue_add_plugin(segue_vmp vmp.cpp)
target_link_libraries(segue_vmp PRIVATE nlohmann_json::nlohmann_json Eigen3::Eigen)
