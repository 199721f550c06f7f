# The plugin-support library: config readers, model tags and demonstration helpers the bundled
# plugins share, linked statically into each (segue_add_plugin_library).
segue_add_plugin_library(segue_plugin_support config_readers.cpp demonstrations.cpp model_tag.cpp)
target_link_libraries(segue_plugin_support PUBLIC segue::abi nlohmann_json::nlohmann_json)
