foreach(name camera_model polynomial pinhole fisheye orthographic rig xslit pushbroom glc_classify glc
        catadioptric_sphere ray_grid generic_grid camera_file pixel_matches)
  ncsfm_add_test(NAME ${name} SRCS ${name}_test.cc LINK_LIBS ncsfm_camera)
endforeach()
