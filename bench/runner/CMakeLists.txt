# The synthetic benchmark runner (issue 7): library ncsfm_bench_runner (methods, scenes, scoring, writers) and
# the executable ncsfm_bench. Methods live one family per file and are listed in method_registry.cc.
find_package(gflags REQUIRED)
find_package(Threads REQUIRED)

ncsfm_add_internal_library(NAME ncsfm_bench_runner
  SRCS
    crb.cc
    csv.cc
    families.cc
    markdown_report.cc
    method.cc
    method_registry.cc
    ncsfm_methods.cc
    opengv_adapter.cc
    opengv_methods.cc
    plots.cc
    progress.cc
    results_csv.cc
    robust_matrix_run.cc
    scoring.cc
    statistics.cc
    svg_plot.cc
    sweep.cc
    timed_call.cc
  PUBLIC_LINK_LIBS ncsfm_datagen_lib ncsfm_robust_matrix ncsfm_twoview ncsfm_refine ncsfm_testing ncsfm_classify ncsfm_geometry opengv Threads::Threads)
target_include_directories(ncsfm_bench_runner PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)

add_executable(ncsfm_bench main.cc)
target_compile_options(ncsfm_bench PRIVATE -Wall -Wextra)
target_link_libraries(ncsfm_bench PRIVATE ncsfm_bench_runner gflags)
