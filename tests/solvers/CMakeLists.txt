# X-slit solvers (issue 3).
ncsfm_add_test(NAME essential_xslit_13pt SRCS essential_xslit_13pt_test.cc LINK_LIBS ncsfm_solvers ncsfm_testing)
ncsfm_add_test(NAME essential_xslit_infinite_10pt SRCS essential_xslit_infinite_10pt_test.cc
               LINK_LIBS ncsfm_solvers ncsfm_testing)
