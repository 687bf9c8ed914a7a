# ncsfm_add_library(NAME ncsfm_<module> SRCS ... [PUBLIC_LINK_LIBS ...] [PRIVATE_LINK_LIBS ...])
# One library target per module; dependencies point one way (see ../shared/STYLE.md §2).
# Every module is added to the umbrella target ncsfm (alias ncsfm::ncsfm) and installed.
function(ncsfm_add_library)
  cmake_parse_arguments(ARG "" "NAME" "SRCS;PUBLIC_LINK_LIBS;PRIVATE_LINK_LIBS" ${ARGN})
  add_library(${ARG_NAME} ${ARG_SRCS})
  target_include_directories(${ARG_NAME} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(${ARG_NAME} PUBLIC cxx_std_17)
  target_compile_options(${ARG_NAME} PRIVATE -Wall -Wextra)
  target_link_libraries(${ARG_NAME} PUBLIC ${ARG_PUBLIC_LINK_LIBS} PRIVATE ${ARG_PRIVATE_LINK_LIBS})
  set_target_properties(${ARG_NAME} PROPERTIES EXPORT_NAME ${ARG_NAME})
  install(TARGETS ${ARG_NAME} EXPORT ncsfmTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  set_property(GLOBAL APPEND PROPERTY NCSFM_MODULES ${ARG_NAME})
endfunction()

# ncsfm_add_internal_library: like ncsfm_add_library but never installed (testing helpers).
function(ncsfm_add_internal_library)
  cmake_parse_arguments(ARG "" "NAME" "SRCS;PUBLIC_LINK_LIBS;PRIVATE_LINK_LIBS" ${ARGN})
  add_library(${ARG_NAME} ${ARG_SRCS})
  target_include_directories(${ARG_NAME} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>)
  target_compile_features(${ARG_NAME} PUBLIC cxx_std_17)
  target_compile_options(${ARG_NAME} PRIVATE -Wall -Wextra)
  target_link_libraries(${ARG_NAME} PUBLIC ${ARG_PUBLIC_LINK_LIBS} PRIVATE ${ARG_PRIVATE_LINK_LIBS})
endfunction()

# ncsfm_fuzz_coverage(<source>...): in a fuzzing build (NCSFM_BUILD_FUZZERS with clang: NCSFM_FUZZING), these
# sources of the current directory get libFuzzer's coverage instrumentation (-fsanitize=fuzzer-no-link), which
# guides the fuzz targets' search for inputs. Only the code that decides what an input is (readers, checks,
# dispatch): tracing every comparison of the numerical code beneath made the unit tests of the same sanitizer
# build several times slower (fuzz/README.md).
function(ncsfm_fuzz_coverage)
  if(NCSFM_FUZZING)
    set_property(SOURCE ${ARGN} APPEND PROPERTY COMPILE_OPTIONS -fsanitize=fuzzer-no-link)
  endif()
endfunction()

# ncsfm_add_test(NAME <name> SRCS ... [LINK_LIBS ...])
# Registers the ctest test "<module>/<name>", where <module> is the folder under tests/,
# so that `ctest -R solvers/` runs one module's tests. The test's own sources get
# NCSFM_TEST_COMPILE_OPTIONS (top-level CMakeLists.txt) after the build type's flags.
function(ncsfm_add_test)
  cmake_parse_arguments(ARG "" "NAME" "SRCS;LINK_LIBS" ${ARGN})
  get_filename_component(module ${CMAKE_CURRENT_SOURCE_DIR} NAME)
  set(target test_${module}_${ARG_NAME})
  add_executable(${target} ${ARG_SRCS})
  target_compile_options(${target} PRIVATE -Wall -Wextra ${NCSFM_TEST_COMPILE_OPTIONS})
  target_link_libraries(${target} PRIVATE ${ARG_LINK_LIBS} GTest::gmock GTest::gtest_main)
  add_test(NAME ${module}/${ARG_NAME} COMMAND ${target})
  set_tests_properties(${module}/${ARG_NAME} PROPERTIES TIMEOUT ${NCSFM_TEST_TIMEOUT})
endfunction()
