#!/usr/bin/env bash
# Set up, build, and run the whole test suite:
#  1. the unit tests (ctest, Release build in ./build), then an install of ncsfm into a scratch prefix and a
#     build of tests/cmake_consumer against it;
#  2. the reliability checks (issue 8, fuzz/README.md): the unit tests again under ASan + UBSan
#     (scripts/sanitize.sh), then every libFuzzer target for NCSFM_FUZZ_SECONDS (default 20) seconds each
#     (scripts/fuzz.sh), both from one clang build in ./build-asan (scripts/sanitized_build.sh).
# Each part prints its own PASSED/FAILED line; the script fails if any part fails.
#
#   NCSFM_SKIP_SANITIZERS=1  skip part 2 (quick local runs; CI runs everything)
#   NCSFM_JOBS               build and ctest parallelism (default 2)
# Extra arguments go to cmake for the Release build.
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=${NCSFM_JOBS:-2}
bash scripts/setup.sh
bash scripts/build.sh "$@"
(cd build && ctest --output-on-failure -j"$JOBS")
prefix=$(mktemp -d)
trap 'rm -rf "$prefix" build/cmake_consumer' EXIT
cmake --install build --prefix "$prefix" > /dev/null
cmake -S tests/cmake_consumer -B build/cmake_consumer -G Ninja -DCMAKE_PREFIX_PATH="$prefix" > /dev/null
cmake --build build/cmake_consumer > /dev/null
./build/cmake_consumer/ncsfm_consumer
echo "test: unit tests and install check PASSED"

if [ "${NCSFM_SKIP_SANITIZERS:-0}" = "1" ]; then
  echo "test: sanitizer suite and fuzzers SKIPPED (NCSFM_SKIP_SANITIZERS=1)"
  exit 0
fi
status=0
if bash scripts/sanitize.sh; then
  echo "test: unit tests under ASan + UBSan PASSED"
else
  echo "test: unit tests under ASan + UBSan FAILED"
  status=1
fi
if bash scripts/fuzz.sh; then
  echo "test: fuzz targets PASSED"
else
  echo "test: fuzz targets FAILED"
  status=1
fi
exit $status
