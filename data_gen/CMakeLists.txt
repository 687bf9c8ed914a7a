# ncsfm_datagen: reproducible synthetic two-view worlds (issue 7). Neither the library nor the tool
# is installed; the tool needs gflags (found when apps or tests are built).
add_library(ncsfm_datagen_lib
  number_text.cc world_options.cc world_camera.cc spherical_mirror.cc model_camera.cc model_families.cc epi_camera.cc families.cc
  synthetic_world.cc world_truth.cc)
target_include_directories(ncsfm_datagen_lib PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_compile_features(ncsfm_datagen_lib PUBLIC cxx_std_17)
target_compile_options(ncsfm_datagen_lib PRIVATE -Wall -Wextra)
target_compile_definitions(ncsfm_datagen_lib PRIVATE NCSFM_DATAGEN_VERSION="${PROJECT_VERSION}")
target_link_libraries(ncsfm_datagen_lib
  PUBLIC ncsfm_testing ncsfm_io ncsfm_camera ncsfm_classify ncsfm_geometry ncsfm_util
  PRIVATE nlohmann_json::nlohmann_json)

if(TARGET gflags)
  add_executable(ncsfm_datagen ncsfm_datagen_main.cc)
  target_compile_options(ncsfm_datagen PRIVATE -Wall -Wextra)
  target_link_libraries(ncsfm_datagen PRIVATE ncsfm_datagen_lib ncsfm_flag_check gflags)
endif()

# The robust test matrix of issue 5 (scenes and scoring), shared by tests/twoview and ncsfm_bench.
add_library(ncsfm_robust_matrix robust_matrix.cc)
target_compile_options(ncsfm_robust_matrix PRIVATE -Wall -Wextra)
target_link_libraries(ncsfm_robust_matrix PUBLIC ncsfm_datagen_lib ncsfm_twoview ncsfm_refine ncsfm_testing)
