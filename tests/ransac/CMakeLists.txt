ncsfm_add_test(NAME ransac SRCS ransac_test.cc LINK_LIBS ncsfm_ransac)
