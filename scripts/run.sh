#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: install packages, build, render the demo scene with
# the vehicle to out/render/*.png, then run the default scenario (assets/scenarios/farm_pick.yaml:
# the shipped FFD weights in the loop) and print its summary table. Arguments go to `ffdtb run`
# (another scenario, --out, -j).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
source scripts/common.sh
# The main job runs only ffdtb: the test suites are left to test.sh.
FFDTB_BUILD_TARGETS=ffdtb ffdtb_build build -DCMAKE_BUILD_TYPE=RelWithDebInfo
./build/bin/ffdtb render --scene assets/scenes/demo.xml --out out/render
if [ "$#" -eq 0 ]; then set -- -j 2; fi
./build/bin/ffdtb run "$@"
