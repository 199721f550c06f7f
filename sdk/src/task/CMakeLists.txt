segue_add_library(task
  SOURCES json_reader.cpp csv_table.cpp manifest.cpp checks.cpp task.cpp dataset.cpp
          checkpoint.cpp model_file.cpp training.cpp running.cpp run_output.cpp generate.cpp
  DEPENDS segue::compose segue::host segue::robot segue::weights segue::train segue::exec
          fmt::fmt nlohmann_json::nlohmann_json Eigen3::Eigen)
