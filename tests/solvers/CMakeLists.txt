# Central cameras (finite and infinite centre).
ncsfm_add_test(NAME essential_central_8pt SRCS essential_central_8pt_test.cc
  LINK_LIBS ncsfm_solvers ncsfm_pose ncsfm_testing opengv)
ncsfm_add_test(NAME essential_central_infinite_4pt SRCS essential_central_infinite_4pt_test.cc
  LINK_LIBS ncsfm_solvers ncsfm_pose ncsfm_testing)
