ncsfm_add_library(NAME ncsfm_pose
  SRCS pose_from_xslit_essential.cc
  PUBLIC_LINK_LIBS ncsfm_solvers)
