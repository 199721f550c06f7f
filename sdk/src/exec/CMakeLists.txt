segue_add_library(exec)
