ncsfm_add_library(NAME ncsfm_util
  SRCS status.cc random.cc atomic_file.cc
  PUBLIC_LINK_LIBS Eigen3::Eigen glog::glog)
