# Non-central family (n, af, ai): pose from the linear essential matrices.
ncsfm_add_test(NAME pose_from_noncentral_essential SRCS pose_from_noncentral_essential_test.cc
               LINK_LIBS ncsfm_pose ncsfm_testing opengv)
ncsfm_add_test(NAME pose_from_axial_essential SRCS pose_from_axial_essential_test.cc
               LINK_LIBS ncsfm_pose ncsfm_testing opengv)
