# Unit tests mirror src/ncsfm/<module>/ (one test file per source file).
set(NCSFM_TEST_DIRS util geometry testing classify camera io solvers pose twoview refine ransac sfm data_gen apps bench_runner)
foreach(dir ${NCSFM_TEST_DIRS})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
