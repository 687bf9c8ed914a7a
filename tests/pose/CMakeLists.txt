ncsfm_add_test(NAME cheirality SRCS cheirality_test.cc LINK_LIBS ncsfm_pose ncsfm_testing)
