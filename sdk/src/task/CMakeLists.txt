# The check types are globbed: a new one is a file in checks/ (and its row in checks/registry.cpp).
file(GLOB check_type_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/checks/*.cpp)
segue_add_library(task
  SOURCES json_reader.cpp config_files.cpp csv_table.cpp manifest.cpp checks.cpp ${check_type_sources}
          task.cpp dataset.cpp checkpoint.cpp model_file.cpp training.cpp running.cpp run_output.cpp
          generate.cpp recording.cpp diagnostics.cpp controller.cpp simulation.cpp
  DEPENDS segue::files segue::compose segue::host segue::robot segue::weights segue::train segue::exec
          fmt::fmt nlohmann_json::nlohmann_json Eigen3::Eigen)
