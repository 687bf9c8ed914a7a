ncsfm_add_library(NAME ncsfm_ransac
  SRCS sampler.cc relative_pose_estimator.cc
  PUBLIC_LINK_LIBS ncsfm_pose ncsfm_util)
