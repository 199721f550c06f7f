# Input opening and output commits (segue/files/files.hpp): below every module that reads or writes.
segue_add_library(files SOURCES files.cpp DEPENDS fmt::fmt)
