#!/usr/bin/env bash
# Builds the unit tests with AddressSanitizer + UndefinedBehaviorSanitizer in ./build-asan (clang-14, Debug
# with -O1, benchmarks off; scripts/sanitized_build.sh, which scripts/fuzz.sh shares: the same directory also
# holds the fuzz targets) and runs them with ctest. scripts/test.sh runs it after the normal suite. Any
# sanitizer report fails the test that triggered it. Statistical tests are skipped and trial loops shortened
# in this build (src/ncsfm/testing/sanitizers.h). Extra arguments go to ctest (e.g. -R classify/).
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

bash scripts/sanitized_build.sh "$BUILD_DIR"

# halt_on_error/abort: the first report ends the test with a failure. detect_leaks: LeakSanitizer too.
export ASAN_OPTIONS="abort_on_error=1:detect_leaks=1:disable_coredump=1:strict_string_checks=1:${ASAN_OPTIONS:-}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:${UBSAN_OPTIONS:-}"
(cd "$BUILD_DIR" && ctest --output-on-failure -j"$JOBS" "$@")
