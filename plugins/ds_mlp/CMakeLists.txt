segue_add_plugin(segue_ds_mlp ds_mlp.cpp)
target_link_libraries(segue_ds_mlp PRIVATE nlohmann_json::nlohmann_json)
