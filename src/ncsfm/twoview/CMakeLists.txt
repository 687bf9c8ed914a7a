ncsfm_add_library(NAME ncsfm_twoview
  SRCS estimate_relative_pose.cc estimate_relative_pose_robust.cc estimate_relative_pose_refined.cc
  PUBLIC_LINK_LIBS ncsfm_refine ncsfm_ransac ncsfm_pose ncsfm_solvers ncsfm_classify ncsfm_geometry)
# Fuzzed (fuzz/estimate_relative_pose): the entry point's checks and dispatch.
ncsfm_fuzz_coverage(estimate_relative_pose.cc)
