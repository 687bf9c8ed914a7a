#!/usr/bin/env bash
# Builds the unit tests with AddressSanitizer + UndefinedBehaviorSanitizer (-DNCSFM_ENABLE_SANITIZERS=ON,
# GCC, Debug with -O1 -g1: assertions stay on, benchmarks off) in ./build-asan and
# runs them with ctest. scripts/test.sh runs it after the normal suite (fuzz/README.md says why this is a
# GCC build and the fuzzers' is a separate clang one). Any sanitizer report
# fails the test that triggered it. Extra arguments go to ctest (e.g. -R classify/).
#
#   NCSFM_ASAN_BUILD_DIR build directory (default build-asan)
#   NCSFM_JOBS           build and ctest parallelism (default 2)
#
# Eigen and prebuilt libraries (libopengv, libceres): see the NCSFM_SANITIZER_DEFINES comment in the
# top-level CMakeLists.txt (EIGEN_MALLOC_ALREADY_ALIGNED=1 keeps the sanitized code ABI-compatible).
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=${NCSFM_JOBS:-2}
BUILD_DIR=${NCSFM_ASAN_BUILD_DIR:-build-asan}

bash scripts/setup.sh
export CCACHE_BASEDIR="$PWD"
# -g1 (line tables: file:line in every report) instead of -g, and the test files themselves at -O0
# (NCSFM_TEST_COMPILE_OPTIONS; the libraries under test keep -O1): this build was the longest part of CI.
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" \
  -DNCSFM_TEST_COMPILE_OPTIONS=-O0 -DNCSFM_ENABLE_SANITIZERS=ON -DNCSFM_BUILD_TESTS=ON -DNCSFM_BUILD_APPS=ON -DNCSFM_BUILD_BENCHMARKS=OFF > /dev/null
cmake --build "$BUILD_DIR" -j"$JOBS"

# halt_on_error/abort: the first report ends the test with a failure. detect_leaks: LeakSanitizer too.
export ASAN_OPTIONS="abort_on_error=1:detect_leaks=1:disable_coredump=1:strict_string_checks=1:${ASAN_OPTIONS:-}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:${UBSAN_OPTIONS:-}"
(cd "$BUILD_DIR" && ctest --output-on-failure -j"$JOBS" "$@")
