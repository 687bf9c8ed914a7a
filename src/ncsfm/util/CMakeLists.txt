ncsfm_add_library(NAME ncsfm_util
  SRCS status.cc random.cc atomic_file.cc
    dense_decompositions_svd.cc dense_decompositions_qr.cc dense_decompositions_eigen.cc
  PUBLIC_LINK_LIBS Eigen3::Eigen glog::glog)
