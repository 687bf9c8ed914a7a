ncsfm_add_test(NAME pose_from_xslit_essential SRCS pose_from_xslit_essential_test.cc
               LINK_LIBS ncsfm_pose ncsfm_testing opengv)
