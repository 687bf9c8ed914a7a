ncsfm_add_library(NAME ncsfm_camera
  SRCS camera_model.cc polynomial.cc pinhole.cc fisheye.cc orthographic.cc rig.cc xslit.cc pushbroom.cc
       glc_classify.cc glc.cc catadioptric_sphere.cc ray_grid.cc generic_grid.cc camera_file.cc pixel_matches.cc
  PUBLIC_LINK_LIBS ncsfm_classify
  PRIVATE_LINK_LIBS nlohmann_json::nlohmann_json)
# Fuzzed (fuzz/camera_file): the camera-file reader and the ray-grid format.
ncsfm_fuzz_coverage(camera_file.cc ray_grid.cc)
