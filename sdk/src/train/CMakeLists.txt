segue_add_library(train
  SOURCES adam.cpp kkt_loss.cpp trainer.cpp
  DEPENDS segue::weights segue::qp fmt::fmt)
