segue_add_plugin(segue_ds_lpv ds_lpv.cpp)
target_link_libraries(segue_ds_lpv PRIVATE nlohmann_json::nlohmann_json Eigen3::Eigen)
