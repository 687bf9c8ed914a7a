add_executable(ncsfm_demo ncsfm_demo.cc)
target_compile_options(ncsfm_demo PRIVATE -Wall -Wextra)
target_link_libraries(ncsfm_demo PRIVATE ncsfm_twoview ncsfm_testing gflags)
install(TARGETS ncsfm_demo RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

add_executable(ncsfm_calibrate ncsfm_calibrate.cc)
target_compile_options(ncsfm_calibrate PRIVATE -Wall -Wextra)
target_link_libraries(ncsfm_calibrate PRIVATE ncsfm_twoview ncsfm_refine ncsfm_io gflags)
install(TARGETS ncsfm_calibrate RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
