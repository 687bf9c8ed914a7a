# Unit tests of data_gen/ (ncsfm_datagen_lib), one per source file, and smoke tests of the CLI.
ncsfm_add_test(NAME number_text SRCS number_text_test.cc LINK_LIBS ncsfm_datagen_lib)
ncsfm_add_test(NAME world_options SRCS world_options_test.cc LINK_LIBS ncsfm_datagen_lib)
ncsfm_add_test(NAME world_camera SRCS world_camera_test.cc LINK_LIBS ncsfm_datagen_lib)
ncsfm_add_test(NAME model_camera SRCS model_camera_test.cc LINK_LIBS ncsfm_datagen_lib)
ncsfm_add_test(NAME epi_camera SRCS epi_camera_test.cc LINK_LIBS ncsfm_datagen_lib)
ncsfm_add_test(NAME spherical_mirror SRCS spherical_mirror_test.cc LINK_LIBS ncsfm_datagen_lib)
ncsfm_add_test(NAME families SRCS families_test.cc LINK_LIBS ncsfm_datagen_lib)
ncsfm_add_test(NAME synthetic_world SRCS synthetic_world_test.cc LINK_LIBS ncsfm_datagen_lib)
ncsfm_add_test(NAME world_truth SRCS world_truth_test.cc LINK_LIBS ncsfm_datagen_lib nlohmann_json::nlohmann_json)
# Scratch files go under the build tree (::testing::TempDir() reads TEST_TMPDIR).
set_tests_properties(data_gen/world_truth PROPERTIES ENVIRONMENT "TEST_TMPDIR=${CMAKE_CURRENT_BINARY_DIR}/tmp/")

if(TARGET ncsfm_datagen)
  # The executable itself: a success and a bad flag (the exact exit codes are checked by cli_usage).
  add_test(NAME data_gen/cli_run COMMAND ncsfm_datagen --family=two_sphere_mirrors --noise_px=1 --outlier_ratio=0.2
           --random_local_frames --seed=1 --out=${CMAKE_CURRENT_BINARY_DIR}/cli_run)
  add_test(NAME data_gen/cli_bad_flag COMMAND ncsfm_datagen --family=rig --out=${CMAKE_CURRENT_BINARY_DIR}/cli_bad
           --num_corespondences=10)
  set_tests_properties(data_gen/cli_bad_flag PROPERTIES WILL_FAIL TRUE)
  # Exit codes, messages, files and reproducibility (cli_test.cmake).
  foreach(case success usage generation help)
    add_test(NAME data_gen/cli_${case}
             COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:ncsfm_datagen>
                     -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/cli_${case} -DCASE=${case}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.cmake)
    set_tests_properties(data_gen/cli_${case} PROPERTIES TIMEOUT 120)
  endforeach()
endif()
# ctest -j2 starts tests in decreasing COST; CTest's own timings (Testing/Temporary/CTestCostData.txt) replace
# these after a first run, but a fresh CI clone has none, and a long test started last ran alone at the end.
# Seconds measured under the sanitizers (clang ASan + UBSan, 2026-12-24), where the order matters most.
set_tests_properties(data_gen/synthetic_world PROPERTIES COST 119)
set_tests_properties(data_gen/families PROPERTIES COST 61)
set_tests_properties(data_gen/world_truth PROPERTIES COST 35)
