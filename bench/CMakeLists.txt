# Micro-benchmarks (Google Benchmark): each ncsfm solver next to the OpenGV solver for the same data.
add_executable(ncsfm_bench_linear_solvers linear_solvers_benchmark.cc)
target_compile_options(ncsfm_bench_linear_solvers PRIVATE -Wall -Wextra)
target_link_libraries(ncsfm_bench_linear_solvers PRIVATE ncsfm_pose ncsfm_solvers ncsfm_testing opengv
                      benchmark::benchmark)

# Small-sample hypothesis solvers (5-point, 6-point) vs OpenGV, and RANSAC at 50% outliers per class.
add_executable(ncsfm_bench_minimal_solvers minimal_solvers_benchmark.cc)
target_compile_options(ncsfm_bench_minimal_solvers PRIVATE -Wall -Wextra)
target_link_libraries(ncsfm_bench_minimal_solvers PRIVATE ncsfm_ransac ncsfm_solvers ncsfm_testing opengv
                      benchmark::benchmark)

# The two-view refinement against OpenGV's optimize_nonlinear (same rays, same start).
add_executable(ncsfm_bench_refine refine_benchmark.cc)
target_compile_options(ncsfm_bench_refine PRIVATE -Wall -Wextra)
target_link_libraries(ncsfm_bench_refine PRIVATE ncsfm_bench_runner ncsfm_refine ncsfm_testing opengv
                      benchmark::benchmark)

# The synthetic benchmark runner ncsfm_bench (ncsfm and OpenGV side by side).
add_subdirectory(runner)
