ncsfm_add_library(NAME ncsfm_pose
  SRCS
    angular_error.cc
    axis_shift.cc
    cheirality.cc
    linear_relative_pose.cc
    # Non-central family (n, af, ai): pose from the linear essential matrices.
    pose_from_noncentral_essential.cc
    pose_from_axial_essential.cc
    # X-slit cameras.
    pose_from_xslit_essential.cc
    # Central cameras (finite and infinite centre).
    pose_from_central_essential.cc
  PUBLIC_LINK_LIBS ncsfm_solvers ncsfm_geometry)
