ncsfm_add_library(NAME ncsfm_classify
  SRCS camera_class.cc canonical_frame.cc classify_rays.cc transversal_lines.cc
  PUBLIC_LINK_LIBS ncsfm_geometry ncsfm_util)
# Fuzzed (fuzz/classify_rays, estimate_relative_pose): the input checks and the class decision.
ncsfm_fuzz_coverage(classify_rays.cc)
