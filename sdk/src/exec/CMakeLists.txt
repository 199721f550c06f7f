segue_add_library(exec
  SOURCES executor.cpp fixed_weights.cpp run.cpp sequential_weights.cpp
  DEPENDS segue::robot segue::compose segue::qp segue::geometry Eigen3::Eigen)
