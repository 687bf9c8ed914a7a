ncsfm_add_test(NAME ncsfm_calibrate SRCS ncsfm_calibrate_test.cc LINK_LIBS ncsfm_io)
target_compile_definitions(test_apps_ncsfm_calibrate PRIVATE
  NCSFM_CALIBRATE_BIN="$<TARGET_FILE:ncsfm_calibrate>" NCSFM_DATAGEN_BIN="$<TARGET_FILE:ncsfm_datagen>")
add_dependencies(test_apps_ncsfm_calibrate ncsfm_calibrate ncsfm_datagen)
set_tests_properties(apps/ncsfm_calibrate PROPERTIES ENVIRONMENT "TEST_TMPDIR=${CMAKE_CURRENT_BINARY_DIR}/tmp")

ncsfm_add_test(NAME calibrate_matches SRCS calibrate_matches_test.cc LINK_LIBS ncsfm_io)
target_compile_definitions(test_apps_calibrate_matches PRIVATE
  NCSFM_CALIBRATE_BIN="$<TARGET_FILE:ncsfm_calibrate>" NCSFM_DATAGEN_BIN="$<TARGET_FILE:ncsfm_datagen>")
add_dependencies(test_apps_calibrate_matches ncsfm_calibrate ncsfm_datagen)
set_tests_properties(apps/calibrate_matches PROPERTIES ENVIRONMENT "TEST_TMPDIR=${CMAKE_CURRENT_BINARY_DIR}/tmp_matches")

# 10^6 correspondences (issue 6): about 10 s to generate and 10-20 s to solve on one core. Memory bounds of a
# Release build: not registered in sanitizer builds (which multiply memory and time).
if(NOT NCSFM_ENABLE_SANITIZERS)
  ncsfm_add_test(NAME calibrate_large SRCS calibrate_large_test.cc LINK_LIBS ncsfm_io)
  target_compile_definitions(test_apps_calibrate_large PRIVATE
    NCSFM_CALIBRATE_BIN="$<TARGET_FILE:ncsfm_calibrate>" NCSFM_DATAGEN_BIN="$<TARGET_FILE:ncsfm_datagen>")
  add_dependencies(test_apps_calibrate_large ncsfm_calibrate ncsfm_datagen)
  set_tests_properties(apps/calibrate_large PROPERTIES LABELS "large" TIMEOUT 180
    ENVIRONMENT "TEST_TMPDIR=${CMAKE_CURRENT_BINARY_DIR}/tmp_large")
endif()
ncsfm_add_test(NAME ncsfm_calibrate_degenerate SRCS ncsfm_calibrate_degenerate_test.cc
  LINK_LIBS ncsfm_io ncsfm_testing ncsfm_robust_matrix)
target_compile_definitions(test_apps_ncsfm_calibrate_degenerate PRIVATE NCSFM_CALIBRATE_BIN="$<TARGET_FILE:ncsfm_calibrate>")
add_dependencies(test_apps_ncsfm_calibrate_degenerate ncsfm_calibrate)
set_tests_properties(apps/ncsfm_calibrate_degenerate PROPERTIES ENVIRONMENT "TEST_TMPDIR=${CMAKE_CURRENT_BINARY_DIR}/tmp")
