# The learning unit (the bump diffeomorphism, its fit and the speed profile) is a static library of
# its own, linked into the plugin and directly into tests/skills.
segue_add_plugin_library(segue_ds_diffeo_learning diffeo.cpp)
segue_add_plugin(segue_ds_diffeo ds_diffeo.cpp)
target_link_libraries(segue_ds_diffeo PRIVATE segue_ds_diffeo_learning segue_plugin_support
                                              nlohmann_json::nlohmann_json)
