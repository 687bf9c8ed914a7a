# Ray-correspondence files, pixel-match files and the result JSON (shared/RAYFILE.md).
# nlohmann_json stays PRIVATE: no public header includes it.
ncsfm_add_library(NAME ncsfm_io
  SRCS file_metadata.cc text_table.cc ray_file.cc match_file.cc result_json.cc
  PUBLIC_LINK_LIBS ncsfm_classify ncsfm_geometry ncsfm_util Eigen3::Eigen
  PRIVATE_LINK_LIBS nlohmann_json::nlohmann_json)
# Fuzzed (fuzz/ray_file, match_file, result_json): every reader and writer.
ncsfm_fuzz_coverage(file_metadata.cc text_table.cc ray_file.cc match_file.cc result_json.cc)
