segue_add_library(robot)
