ncsfm_add_library(NAME ncsfm_solvers
  SRCS null_space.cc
    # Central cameras (finite and infinite centre).
    essential_central_8pt.cc
    essential_central_infinite_4pt.cc
  PUBLIC_LINK_LIBS ncsfm_classify ncsfm_geometry)
