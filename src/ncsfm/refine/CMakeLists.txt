# Ceres refinement of two-view generalised relative poses. The Ceres-heavy translation units are
# cost_functions.cc (autodiff cost functions), refine_relative_pose.cc and refine_planar_relative_pose.cc
# (problems and solvers); the autodiff manifold of central-infinite poses is small.
ncsfm_add_library(NAME ncsfm_refine
  SRCS cost_functions.cc manifolds.cc pose_covariance.cc refine_input.cc refine_relative_pose.cc
       refine_planar_relative_pose.cc
  PUBLIC_LINK_LIBS ncsfm_pose ncsfm_classify ncsfm_geometry Ceres::ceres)
