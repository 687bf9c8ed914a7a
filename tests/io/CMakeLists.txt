ncsfm_add_test(NAME file_metadata SRCS file_metadata_test.cc LINK_LIBS ncsfm_io)
ncsfm_add_test(NAME text_table SRCS text_table_test.cc LINK_LIBS ncsfm_io)
ncsfm_add_test(NAME ray_file SRCS ray_file_test.cc LINK_LIBS ncsfm_io ncsfm_testing)
ncsfm_add_test(NAME match_file SRCS match_file_test.cc LINK_LIBS ncsfm_io)
ncsfm_add_test(NAME result_json SRCS result_json_test.cc LINK_LIBS ncsfm_io nlohmann_json::nlohmann_json)

# Scratch files go under the build tree (::testing::TempDir() reads TEST_TMPDIR).
foreach(test file_metadata text_table ray_file match_file result_json)
  set_tests_properties(io/${test} PROPERTIES ENVIRONMENT "TEST_TMPDIR=${CMAKE_CURRENT_BINARY_DIR}/tmp")
endforeach()
