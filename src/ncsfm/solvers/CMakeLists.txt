ncsfm_add_library(NAME ncsfm_solvers
  SRCS null_space.cc
  PUBLIC_LINK_LIBS ncsfm_classify ncsfm_geometry)
