segue_add_library(qp)
