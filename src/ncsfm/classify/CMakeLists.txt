ncsfm_add_library(NAME ncsfm_classify
  SRCS camera_class.cc canonical_frame.cc
  PUBLIC_LINK_LIBS ncsfm_geometry)
