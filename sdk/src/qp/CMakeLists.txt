segue_add_library(qp SOURCES active_set.cpp backward.cpp DEPENDS Eigen3::Eigen)
