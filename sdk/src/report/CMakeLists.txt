segue_add_library(report
  SOURCES svg_plot.cpp report.cpp
  DEPENDS segue::task segue::compose segue::robot fmt::fmt nlohmann_json::nlohmann_json Eigen3::Eigen)
