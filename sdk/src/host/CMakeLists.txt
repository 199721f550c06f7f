segue_add_library(host)
