segue_add_library(task
  SOURCES json_reader.cpp config_files.cpp csv_table.cpp manifest.cpp checks.cpp task.cpp dataset.cpp pipeline.cpp generate.cpp
  DEPENDS segue::compose segue::host segue::robot segue::weights segue::train segue::exec
          fmt::fmt nlohmann_json::nlohmann_json Eigen3::Eigen)
