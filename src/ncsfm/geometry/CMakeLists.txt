ncsfm_add_library(NAME ncsfm_geometry
  SRCS rigid3.cc plucker_line.cc generalized_essential.cc triangulation.cc scene_plane.cc
  PUBLIC_LINK_LIBS ncsfm_util Eigen3::Eigen)
