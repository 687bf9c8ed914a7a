#!/usr/bin/env bash
# Configures the ONE sanitized build directory shared by scripts/sanitize.sh (the unit tests under ASan +
# UBSan) and scripts/fuzz.sh (the libFuzzer targets): clang-14, every library instrumented with
# -fsanitize=fuzzer-no-link,address,undefined, tests and apps on, benchmarks off. Debug keeps the
# assertions (Eigen's bounds checks, glog DCHECKs) on; -O1 keeps the binaries fast and
# -gline-tables-only keeps file:line in sanitizer reports at a fraction of -g's compile time.
# Installs clang-14 and its runtimes if missing. Prints the build directory.
#
#   NCSFM_ASAN_BUILD_DIR build directory (default build-asan)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${NCSFM_ASAN_BUILD_DIR:-build-asan}

bash scripts/setup.sh >&2
packages=(clang-14 libclang-rt-14-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "asan_build: installing ${missing[*]}" >&2
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq >&2
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi

export CCACHE_BASEDIR="$PWD"
CC=clang-14 CXX=clang++-14 cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Debug \
  -DCMAKE_CXX_FLAGS_DEBUG="-O1 -gline-tables-only" -DNCSFM_ENABLE_SANITIZERS=ON -DNCSFM_BUILD_FUZZERS=ON \
  -DNCSFM_BUILD_TESTS=ON -DNCSFM_BUILD_APPS=ON -DNCSFM_BUILD_BENCHMARKS=OFF > /dev/null
echo "$BUILD_DIR"
