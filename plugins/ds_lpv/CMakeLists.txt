# The learning algorithms (GMM EM, the Lyapunov fit) are a static library of their own, linked
# into the plugin and directly into tests/skills.
segue_add_plugin_library(segue_ds_lpv_learning gmm.cpp lyapunov.cpp)
target_link_libraries(segue_ds_lpv_learning PUBLIC Eigen3::Eigen)
segue_add_plugin(segue_ds_lpv ds_lpv.cpp)
target_link_libraries(segue_ds_lpv PRIVATE segue_ds_lpv_learning segue_plugin_support
                                           nlohmann_json::nlohmann_json Eigen3::Eigen)
