# Tests of the benchmark runner (bench/runner/), built with the benchmarks.
if(NCSFM_BUILD_BENCHMARKS)
  foreach(name statistics csv svg_plot markdown_report progress scoring families opengv_methods sweep timed_call plots)
    ncsfm_add_test(NAME ${name} SRCS ${name}_test.cc LINK_LIBS ncsfm_bench_runner)
  endforeach()
  # The bound is checked against a maximum-likelihood bundle adjustment written with Ceres.
  ncsfm_add_test(NAME crb SRCS crb_test.cc LINK_LIBS ncsfm_bench_runner Ceres::ceres)
  # Families left out on purpose (glc-epi: the pose is not estimable) are refused by name with the reason.
  add_test(NAME bench_runner/cli_refuses_excluded
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:ncsfm_bench> -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/cli_excluded
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_refuses_excluded.cmake)
endif()
