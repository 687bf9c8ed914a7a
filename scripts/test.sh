#!/usr/bin/env bash
# Set up, build, and run the whole test suite: the unit tests (ctest), then an install of ncsfm
# into a scratch prefix and a build of tests/cmake_consumer against it.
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
