ncsfm_add_test(NAME estimate_relative_pose SRCS estimate_relative_pose_test.cc LINK_LIBS ncsfm_twoview ncsfm_testing)
ncsfm_add_test(NAME estimate_relative_pose_robust SRCS estimate_relative_pose_robust_test.cc
  LINK_LIBS ncsfm_twoview ncsfm_testing)
ncsfm_add_test(NAME estimate_relative_pose_refined SRCS estimate_relative_pose_refined_test.cc
  LINK_LIBS ncsfm_twoview ncsfm_datagen_lib ncsfm_robust_matrix ncsfm_testing)
# The robust matrix of issue 5: one CTest per family (gtest filter), so that ctest -j2 spreads the cells.
add_executable(test_twoview_robust_matrix robust_matrix_test.cc)
target_compile_options(test_twoview_robust_matrix PRIVATE -Wall -Wextra ${NCSFM_TEST_COMPILE_OPTIONS})
target_link_libraries(test_twoview_robust_matrix PRIVATE ncsfm_robust_matrix GTest::gmock GTest::gtest_main)
foreach(family rig axial_bar spherical_mirror central xslit pushbroom random_rays planar_stereo)
  add_test(NAME twoview/robust_matrix/${family} COMMAND test_twoview_robust_matrix --gtest_filter=*/${family}_N*)
  set_tests_properties(twoview/robust_matrix/${family} PROPERTIES TIMEOUT ${NCSFM_TEST_TIMEOUT})
endforeach()
ncsfm_add_test(NAME degenerate_catalogue SRCS degenerate_catalogue_test.cc LINK_LIBS ncsfm_twoview ncsfm_testing)
# Longest tests first under ctest -j (COST: see tests/data_gen/CMakeLists.txt).
set_tests_properties(twoview/estimate_relative_pose_robust PROPERTIES COST 87)
set_tests_properties(twoview/estimate_relative_pose PROPERTIES COST 30)
