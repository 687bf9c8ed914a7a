find_package(Threads REQUIRED)
ncsfm_add_test(NAME atomic_file SRCS atomic_file_test.cc LINK_LIBS ncsfm_util Threads::Threads)
set_tests_properties(util/atomic_file PROPERTIES ENVIRONMENT "TEST_TMPDIR=${CMAKE_CURRENT_BINARY_DIR}/tmp")
