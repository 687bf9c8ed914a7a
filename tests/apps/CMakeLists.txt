ncsfm_add_test(NAME ncsfm_calibrate SRCS ncsfm_calibrate_test.cc LINK_LIBS ncsfm_io)
target_compile_definitions(test_apps_ncsfm_calibrate PRIVATE
  NCSFM_CALIBRATE_BIN="$<TARGET_FILE:ncsfm_calibrate>" NCSFM_DATAGEN_BIN="$<TARGET_FILE:ncsfm_datagen>")
add_dependencies(test_apps_ncsfm_calibrate ncsfm_calibrate ncsfm_datagen)
set_tests_properties(apps/ncsfm_calibrate PROPERTIES ENVIRONMENT "TEST_TMPDIR=${CMAKE_CURRENT_BINARY_DIR}/tmp")
ncsfm_add_test(NAME ncsfm_calibrate_degenerate SRCS ncsfm_calibrate_degenerate_test.cc LINK_LIBS ncsfm_io ncsfm_testing)
target_compile_definitions(test_apps_ncsfm_calibrate_degenerate PRIVATE NCSFM_CALIBRATE_BIN="$<TARGET_FILE:ncsfm_calibrate>")
add_dependencies(test_apps_ncsfm_calibrate_degenerate ncsfm_calibrate)
set_tests_properties(apps/ncsfm_calibrate_degenerate PROPERTIES ENVIRONMENT "TEST_TMPDIR=${CMAKE_CURRENT_BINARY_DIR}/tmp")
