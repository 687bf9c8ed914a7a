ncsfm_add_library(NAME ncsfm_pose
  SRCS cheirality.cc
  PUBLIC_LINK_LIBS ncsfm_solvers ncsfm_geometry)
