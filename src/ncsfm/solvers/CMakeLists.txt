ncsfm_add_library(NAME ncsfm_solvers
  SRCS null_space.cc
    # Non-central family (n, af, ai): linear essential solvers.
    essential_noncentral_17pt.cc
    essential_axial_16pt.cc
    essential_axial_infinite_11pt.cc
    # X-slit cameras (two finite slits; finite + infinite slit).
    essential_xslit_13pt.cc
    essential_xslit_infinite_10pt.cc
    # Central cameras (finite and infinite centre).
    essential_central_8pt.cc
    essential_central_infinite_4pt.cc
    # Minimal non-linear solvers (RANSAC hypotheses).
    generalized_relative_pose_6pt.cc
    central_relative_pose_5pt.cc
  PUBLIC_LINK_LIBS ncsfm_classify ncsfm_geometry
  # OpenGV's five-point solvers (central_relative_pose_5pt.cc); not in any public header.
  PRIVATE_LINK_LIBS opengv)
# The six-point solver's kernels (most of a RANSAC run's time) at -O3 in optimised builds: GCC then inlines
# Eigen's small fixed-size products, which it calls out of line at -O2. Callgrind, 10 robust-matrix pushbroom
# trials at N = 100, 50% outliers (whole process): 1311.7 M -> 1117.9 M instructions (-14.8%). Portable
# (no -march); not in the sanitizer build (Debug).
set_source_files_properties(generalized_relative_pose_6pt.cc PROPERTIES
  COMPILE_OPTIONS "$<$<OR:$<CONFIG:Release>,$<CONFIG:RelWithDebInfo>>:-O3>")
