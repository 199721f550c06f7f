segue_add_library(train)
