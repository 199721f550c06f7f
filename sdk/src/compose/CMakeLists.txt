segue_add_library(compose SOURCES blend_layout.cpp DEPENDS segue::geometry fmt::fmt)
