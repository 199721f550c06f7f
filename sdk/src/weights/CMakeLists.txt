segue_add_library(weights)
