segue_add_library(weights
  SOURCES random.cpp mlp.cpp weight_model.cpp diagonal_weights.cpp full_weights.cpp
          phase_table_weights.cpp
  DEPENDS segue::compose segue::qp Eigen3::Eigen nlohmann_json::nlohmann_json fmt::fmt)
