# Ceres refinement of two-view generalised relative poses. The Ceres-heavy translation units are
# cost_functions.cc (autodiff cost functions) and refine_relative_pose.cc (problem and solver); the
# autodiff manifold of central-infinite poses is small.
ncsfm_add_library(NAME ncsfm_refine
  SRCS cost_functions.cc manifolds.cc pose_covariance.cc refine_relative_pose.cc
  PUBLIC_LINK_LIBS ncsfm_pose ncsfm_classify ncsfm_geometry Ceres::ceres)
