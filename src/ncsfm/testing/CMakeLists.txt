# Synthetic scenes for tests, benchmarks and data_gen. Not installed.
ncsfm_add_internal_library(NAME ncsfm_testing
  SRCS synthetic_scene.cc
  PUBLIC_LINK_LIBS ncsfm_classify ncsfm_geometry ncsfm_util)
