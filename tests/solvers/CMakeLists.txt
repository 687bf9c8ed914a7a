# Non-central family (n, af, ai) linear solvers.
ncsfm_add_test(NAME null_space SRCS null_space_test.cc LINK_LIBS ncsfm_solvers)
ncsfm_add_test(NAME essential_noncentral_17pt SRCS essential_noncentral_17pt_test.cc
               LINK_LIBS ncsfm_pose ncsfm_testing opengv)
ncsfm_add_test(NAME essential_axial_16pt SRCS essential_axial_16pt_test.cc LINK_LIBS ncsfm_pose ncsfm_testing opengv)
ncsfm_add_test(NAME essential_axial_infinite_11pt SRCS essential_axial_infinite_11pt_test.cc
               LINK_LIBS ncsfm_pose ncsfm_testing opengv)
# X-slit solvers (issue 3).
ncsfm_add_test(NAME essential_xslit_13pt SRCS essential_xslit_13pt_test.cc LINK_LIBS ncsfm_solvers ncsfm_testing)
ncsfm_add_test(NAME essential_xslit_infinite_10pt SRCS essential_xslit_infinite_10pt_test.cc
               LINK_LIBS ncsfm_solvers ncsfm_testing)
# Central cameras (finite and infinite centre).
ncsfm_add_test(NAME essential_central_8pt SRCS essential_central_8pt_test.cc
  LINK_LIBS ncsfm_solvers ncsfm_pose ncsfm_testing opengv)
ncsfm_add_test(NAME essential_central_infinite_4pt SRCS essential_central_infinite_4pt_test.cc
  LINK_LIBS ncsfm_solvers ncsfm_pose ncsfm_testing)
# Minimal non-linear solvers.
ncsfm_add_test(NAME generalized_relative_pose_6pt SRCS generalized_relative_pose_6pt_test.cc
  LINK_LIBS ncsfm_solvers ncsfm_testing opengv)
ncsfm_add_test(NAME central_relative_pose_5pt SRCS central_relative_pose_5pt_test.cc
  LINK_LIBS ncsfm_solvers ncsfm_pose ncsfm_testing)
