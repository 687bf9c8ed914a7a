#!/usr/bin/env bash
# Configures and builds ncsfm in ./build (Release, -O2). Extra arguments go to cmake.
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=${NCSFM_JOBS:-2}
BUILD_DIR=${NCSFM_BUILD_DIR:-build}
# ccache (if installed) hashes paths relative to the source tree, so fresh clones reuse its cache.
export CCACHE_BASEDIR="$PWD"
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release "$@"
cmake --build "$BUILD_DIR" -j"$JOBS"
