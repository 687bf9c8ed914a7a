#!/usr/bin/env bash
# The main job: set up, build, and run the demo on built-in synthetic data
# (a non-central 4-camera rig: estimate the relative pose, print it against the ground truth).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
./build/apps/ncsfm_demo "$@"
