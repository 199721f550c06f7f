segue_add_plugin(segue_dmp dmp.cpp)
target_link_libraries(segue_dmp PRIVATE nlohmann_json::nlohmann_json)
