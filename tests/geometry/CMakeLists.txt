ncsfm_add_test(NAME plucker_line SRCS plucker_line_test.cc LINK_LIBS ncsfm_geometry)
ncsfm_add_test(NAME rigid3 SRCS rigid3_test.cc LINK_LIBS ncsfm_geometry)
ncsfm_add_test(NAME generalized_essential SRCS generalized_essential_test.cc LINK_LIBS ncsfm_geometry)
ncsfm_add_test(NAME triangulation SRCS triangulation_test.cc LINK_LIBS ncsfm_geometry)
