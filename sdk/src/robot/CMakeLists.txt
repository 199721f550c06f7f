# URDF chains: urdfdom parses, KDL computes. KDL ships no CMake target on Debian 12: pkg-config.
# Both are PRIVATE (our headers do not include theirs), but a static segue_robot still hands their
# link lines to its consumers, so segueConfig.cmake finds them again (cmake/segueConfig.cmake.in).
find_package(PkgConfig REQUIRED)
pkg_check_modules(segue_kdl REQUIRED IMPORTED_TARGET GLOBAL orocos-kdl)
find_package(urdfdom REQUIRED CONFIG)

segue_add_library(robot
  SOURCES model.cpp planar_tree.cpp paper_robots.cpp task_map.cpp description.cpp urdf_chain.cpp
          inverse_kinematics.cpp
  DEPENDS segue::files segue::geometry nlohmann_json::nlohmann_json fmt::fmt)
target_link_libraries(segue_robot PRIVATE PkgConfig::segue_kdl urdfdom::urdfdom_model)
