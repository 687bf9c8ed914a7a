#!/usr/bin/env bash
# Configures the ASan + UBSan build that scripts/sanitize.sh (unit tests) and scripts/fuzz.sh (libFuzzer
# targets) share, and builds the given targets in it (all targets when none are given). One clang-14 build
# directory for both: every library is compiled once, with -fsanitize=fuzzer-no-link,address,undefined
# (-DNCSFM_BUILD_FUZZERS=ON, which implies -DNCSFM_ENABLE_SANITIZERS=ON; tests link without libFuzzer).
# Debug keeps assertions (Eigen's bounds checks, glog DCHECKs) on; -O1 keeps tests and fuzzers fast;
# -gline-tables-only keeps file:line in sanitizer reports at a fraction of -g's compile time.
# Installs the Debian packages (scripts/setup.sh) and clang-14 with its fuzzer and sanitizer runtimes if missing.
#
#   NCSFM_ASAN_BUILD_DIR build directory (default build-asan)
#   NCSFM_JOBS           build parallelism (default 2)
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=${NCSFM_JOBS:-2}
BUILD_DIR=${NCSFM_ASAN_BUILD_DIR:-build-asan}

bash scripts/setup.sh
clang_packages=(clang-14 libclang-rt-14-dev)
missing=()
for p in "${clang_packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "asan_build: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

export CCACHE_BASEDIR="$PWD"
# -gline-tables-only makes ccache hash the build directory by default; paths are relative to CCACHE_BASEDIR, so
# other checkouts (fresh clones) can share the cache.
export CCACHE_NOHASHDIR=1
CC=clang-14 CXX=clang++-14 cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Debug \
  -DCMAKE_CXX_FLAGS_DEBUG="-O1 -gline-tables-only" -DNCSFM_BUILD_FUZZERS=ON -DNCSFM_BUILD_TESTS=ON \
  -DNCSFM_BUILD_APPS=ON -DNCSFM_BUILD_BENCHMARKS=OFF > /dev/null
if [ $# -gt 0 ]; then
  cmake --build "$BUILD_DIR" -j"$JOBS" --target "$@"
else
  cmake --build "$BUILD_DIR" -j"$JOBS"
fi
