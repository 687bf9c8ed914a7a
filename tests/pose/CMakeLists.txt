ncsfm_add_test(NAME cheirality SRCS cheirality_test.cc LINK_LIBS ncsfm_pose ncsfm_testing)
ncsfm_add_test(NAME axis_shift SRCS axis_shift_test.cc LINK_LIBS ncsfm_pose ncsfm_util)
# Non-central family (n, af, ai): pose from the linear essential matrices.
ncsfm_add_test(NAME pose_from_noncentral_essential SRCS pose_from_noncentral_essential_test.cc
               LINK_LIBS ncsfm_pose ncsfm_testing opengv)
ncsfm_add_test(NAME pose_from_axial_essential SRCS pose_from_axial_essential_test.cc
               LINK_LIBS ncsfm_pose ncsfm_testing opengv)
# The class dispatch: linear essential matrix, then pose extraction.
ncsfm_add_test(NAME linear_relative_pose SRCS linear_relative_pose_test.cc LINK_LIBS ncsfm_pose ncsfm_testing)
# X-slit cameras.
ncsfm_add_test(NAME pose_from_xslit_essential SRCS pose_from_xslit_essential_test.cc
               LINK_LIBS ncsfm_pose ncsfm_testing opengv)
# Central cameras (finite and infinite centre).
ncsfm_add_test(NAME pose_from_central_essential SRCS pose_from_central_essential_test.cc
  LINK_LIBS ncsfm_pose ncsfm_testing)
# Longest tests first under ctest -j (COST: see tests/data_gen/CMakeLists.txt).
set_tests_properties(pose/pose_from_xslit_essential PROPERTIES COST 33)
