segue_add_library(geometry SOURCES manifold.cpp DEPENDS Eigen3::Eigen)
