# The learning algorithm (the RBF ridge fit) is a static library of its own, linked into the plugin
# and directly into tests/skills.
segue_add_plugin_library(segue_vmp_learning rbf.cpp)
target_link_libraries(segue_vmp_learning PUBLIC Eigen3::Eigen)
segue_add_plugin(segue_vmp vmp.cpp)
target_link_libraries(segue_vmp PRIVATE segue_vmp_learning segue_plugin_support
                                        nlohmann_json::nlohmann_json Eigen3::Eigen)
