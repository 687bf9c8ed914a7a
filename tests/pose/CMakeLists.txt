ncsfm_add_test(NAME cheirality SRCS cheirality_test.cc LINK_LIBS ncsfm_pose ncsfm_testing)
# X-slit cameras.
ncsfm_add_test(NAME pose_from_xslit_essential SRCS pose_from_xslit_essential_test.cc
               LINK_LIBS ncsfm_pose ncsfm_testing opengv)
# Central cameras (finite and infinite centre).
ncsfm_add_test(NAME pose_from_central_essential SRCS pose_from_central_essential_test.cc
  LINK_LIBS ncsfm_pose ncsfm_testing)
