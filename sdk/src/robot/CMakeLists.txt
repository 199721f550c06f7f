segue_add_library(robot
  SOURCES model.cpp planar_tree.cpp paper_robots.cpp task_map.cpp description.cpp
  DEPENDS segue::geometry nlohmann_json::nlohmann_json fmt::fmt)
