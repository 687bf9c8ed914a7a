ncsfm_add_library(NAME ncsfm_ransac
  SRCS sampler.cc
  PUBLIC_LINK_LIBS ncsfm_util)
