ncsfm_add_library(NAME ncsfm_pose
  SRCS
    cheirality.cc
    # Central cameras (finite and infinite centre).
    pose_from_central_essential.cc
  PUBLIC_LINK_LIBS ncsfm_solvers ncsfm_geometry)
