#!/usr/bin/env bash
# Configures and builds the sanitizer build directory that scripts/sanitize.sh (the unit tests) and
# scripts/fuzz.sh (the libFuzzer targets) share, so that CI compiles the sanitized libraries once:
# clang-14 with ASan + UBSan everywhere and libFuzzer's coverage instrumentation on the sources the fuzz
# targets explore (ncsfm_fuzz_coverage in cmake/NcsfmHelpers.cmake; fuzz/README.md says why).
# Debug keeps assertions (Eigen's bounds checks, glog's DCHECKs) on; -O1 keeps the numerical tests and the
# fuzzers fast; -gline-tables-only keeps file:line in every report at a fraction of -g's compile time; the
# test files themselves compile at -O0 (NCSFM_TEST_COMPILE_OPTIONS; the libraries under test keep -O1).
#
#   bash scripts/sanitized_build.sh <build dir> [target...]   (no target: everything)
#   NCSFM_JOBS  build parallelism (default 2)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${1:?usage: sanitized_build.sh <build dir> [target...]}
shift
JOBS=${NCSFM_JOBS:-2}
bash scripts/setup.sh --clang
export CCACHE_BASEDIR="$PWD"
CC=clang-14 CXX=clang++-14 cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Debug \
  -DCMAKE_CXX_FLAGS_DEBUG="-O1 -gline-tables-only" -DNCSFM_TEST_COMPILE_OPTIONS=-O0 \
  -DNCSFM_BUILD_FUZZERS=ON -DNCSFM_BUILD_TESTS=ON -DNCSFM_BUILD_APPS=ON -DNCSFM_BUILD_BENCHMARKS=OFF > /dev/null
targets=()
for t in "$@"; do targets+=(--target "$t"); done
cmake --build "$BUILD_DIR" -j"$JOBS" "${targets[@]}"
