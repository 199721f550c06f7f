segue_add_library(task)
