#!/usr/bin/env bash
# Installs ncsfm's build dependencies from Debian 12 packages. Idempotent: when every package is
# already installed it only checks (no apt-get update), so it costs a second.
#   --clang  also clang-14 and its sanitizer and libFuzzer runtimes (the sanitizer build: scripts/sanitize.sh)
set -euo pipefail
packages=(
  build-essential cmake ninja-build ccache pkg-config
  libeigen3-dev libceres-dev libgoogle-glog-dev libgflags-dev
  libgtest-dev libgmock-dev libopengv-dev python3-opengv
  libbenchmark-dev pybind11-dev python3-dev python3-numpy nlohmann-json3-dev
)
for arg in "$@"; do
  case "$arg" in
    --clang) packages+=(clang-14 libclang-rt-14-dev) ;;
    *) echo "setup: unknown argument '$arg' (known: --clang)" >&2; exit 2 ;;
  esac
done
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi
echo "setup: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
