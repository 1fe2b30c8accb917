#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine, builds and runs the whole test suite.
#   scripts/test.sh              Release-with-debug-info build in build/, warnings as errors
#   scripts/test.sh --sanitize   AddressSanitizer + UBSan build in build-asan/
# Extra arguments after the flags go to ctest (e.g. -L unit, -R Renderer).
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=build
cmake_args=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DFFDTB_WERROR=ON)
if [ "${1:-}" = "--sanitize" ]; then
  shift
  build_dir=build-asan
  # -O2: the render and slow labels run whole episodes, too slow unoptimised under ASan.
  cmake_args=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DFFDTB_SANITIZE=ON)
  # MuJoCo and Mesa are not built with ASan; their one-time allocations are not ours to fix.
  export ASAN_OPTIONS="detect_leaks=0:abort_on_error=1"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
fi
bash scripts/install_deps.sh
source scripts/common.sh
bash scripts/check_format.sh
ffdtb_build "$build_dir" "${cmake_args[@]}"
ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)" "$@"
