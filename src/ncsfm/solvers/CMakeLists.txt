ncsfm_add_library(NAME ncsfm_solvers
  SRCS null_space.cc
  PUBLIC_LINK_LIBS ncsfm_classify ncsfm_geometry)
# X-slit solvers (issue 3).
target_sources(ncsfm_solvers PRIVATE essential_xslit_13pt.cc essential_xslit_infinite_10pt.cc)
