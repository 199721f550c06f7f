# The learning algorithm (LWR of the forcing term) is a static library of its own, linked into the
# plugin and directly into tests/skills.
segue_add_plugin_library(segue_dmp_learning lwr.cpp)
segue_add_plugin(segue_dmp dmp.cpp)
target_link_libraries(segue_dmp PRIVATE segue_dmp_learning segue_plugin_support
                                        nlohmann_json::nlohmann_json)
