#!/usr/bin/env bash
# On the GPU machine: unpack .devdeps/ (made by scripts/device_bundle.sh) and build ffdtb with the
# modules whose dependencies are there (sim/, the EGL renderer, eval/'s benchmarks).
# Usage: bash scripts/device_build.sh BUILD_DIR; then run BUILD_DIR/bin/ffdtb with
#        LD_LIBRARY_PATH printed by this script.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir="${1:-/tmp/ffdtb-build}"
root=/tmp/ffdtb-deps
mkdir -p "$root"
for f in .devdeps/debs/*.deb; do dpkg -x "$f" "$root"; done
# The GL dispatch libraries go where the NVIDIA driver's vendor libraries expect them.
for f in .devdeps/debs/libegl1_*.deb .devdeps/debs/libglvnd0_*.deb .devdeps/debs/libopengl0_*.deb \
         .devdeps/debs/libgl1_*.deb .devdeps/debs/libglx0_*.deb .devdeps/debs/libgles2_*.deb; do
  dpkg -x "$f" /
done
ldconfig
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DFFDTB_BUILD_TESTS=OFF \
  -DFFDTB_MUJOCO_ROOT="$root" -DFFDTB_EGL_INCLUDE_DIR="$root/usr/include" \
  -DCMAKE_PREFIX_PATH="$root/usr" -DCMAKE_IGNORE_PREFIX_PATH=/usr/local/lib/python3.12 >"$build_dir.log" 2>&1 ||
  { cat "$build_dir.log"; exit 1; }
grep "ffdtb:" "$build_dir.log" || true
ninja -C "$build_dir" ffdtb
echo "LD_LIBRARY_PATH=$root/usr/lib/x86_64-linux-gnu"
