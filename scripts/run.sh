#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: install packages, build, render the demo scene with
# the vehicle to out/render/*.png. (Later issues grow this into a full scenario run.)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
source scripts/common.sh
ffdtb_build build -DCMAKE_BUILD_TYPE=RelWithDebInfo
./build/bin/ffdtb render --scene assets/scenes/demo.xml --out out/render "$@"
