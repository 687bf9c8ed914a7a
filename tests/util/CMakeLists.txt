ncsfm_add_test(NAME atomic_file SRCS atomic_file_test.cc LINK_LIBS ncsfm_util)
